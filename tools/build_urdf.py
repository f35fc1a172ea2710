#!/usr/bin/env python3
"""Writes Hearth's articulated furniture models to assets/urdf/. Run from the repository root:

    python3 tools/build_urdf.py

Geometry is in the object's own frame: metres, y up, +z towards the front (the door side), origin
at the centre of the bottom face. Collision boxes double as the visual geometry. Hearth scales a
model to the size a scene gives the piece.
"""
import os

OUT = "assets/urdf"


def fmt(v):
    return " ".join("%.4g" % x for x in v)


def box(name, lo, hi):
    c = [(a + b) / 2 for a, b in zip(lo, hi)]
    s = [b - a for a, b in zip(lo, hi)]
    return f'      <collision name="{name}"><origin xyz="{fmt(c)}"/><geometry><box size="{fmt(s)}"/></geometry></collision>'


def link(name, boxes):
    body = "\n".join(box(n, lo, hi) for n, lo, hi in boxes)
    return f"  <link name=\"{name}\">\n{body}\n  </link>"


def robot(name, size, body, child, joint, kind, origin, axis, upper):
    """The URDF text of a body link and one moving link on a joint from it."""
    w, h, d = size
    return f"""<?xml version="1.0"?>
<!-- Hearth {name}: {w} x {h} x {d} m. Frame: y up, +z front, origin at the bottom centre. -->
<robot name="{name}">
{link("body", body)}
{link(child[0], child[1])}
  <joint name="{joint}" type="{kind}">
    <parent link="body"/>
    <child link="{child[0]}"/>
    <origin xyz="{origin}"/>
    <axis xyz="{axis}"/>
    <limit lower="0" upper="{upper}" effort="10" velocity="1"/>
  </joint>
</robot>
"""


def cabinet_like(name, w, h, d, t, shelves, door_t=0.03, open_rad=1.75):
    """A box open at the front, with shelves, and a door hinged on its left front edge."""
    x, z = w / 2, d / 2
    body = [
        ("back", (-x, 0, -z), (x, h, -z + t)),
        ("left", (-x, 0, -z), (-x + t, h, z - door_t)),
        ("right", (x - t, 0, -z), (x, h, z - door_t)),
        ("bottom", (-x + t, 0, -z + t), (x - t, t, z - door_t)),
        ("top", (-x + t, h - t, -z + t), (x - t, h, z - door_t)),
    ]
    for i, y in enumerate(shelves):
        body.append((f"shelf{i}", (-x + t, y - 0.01, -z + t), (x - t, y + 0.01, z - door_t - 0.01)))
    door = [("door", (0, 0, -door_t), (w, h, 0))]
    # A positive angle about -y swings the door (which runs along +x from the hinge) outwards.
    return robot(name, (w, h, d), body, ("door", door), "door_hinge", "revolute", f"{-x} 0 {z}", "0 -1 0", open_rad)


def drawer(name, w, h, d, t):
    """A frame open at the front and a tray that slides out along +z."""
    x, z = w / 2, d / 2
    frame = [
        ("back", (-x, 0, -z), (x, h, -z + t)),
        ("left", (-x, 0, -z), (-x + t, h, z)),
        ("right", (x - t, 0, -z), (x, h, z)),
        ("top", (-x + t, h - t, -z + t), (x - t, h, z)),
    ]
    inner = x - t - 0.005
    tray = [
        ("front", (-inner, 0.005, z - 0.02), (inner, h - t - 0.005, z)),
        ("bottom", (-inner, 0.005, -z + t + 0.01), (inner, 0.02, z - 0.02)),
        ("tray_back", (-inner, 0.02, -z + t + 0.01), (inner, h * 0.6, -z + t + 0.02)),
    ]
    return robot(name, (w, h, d), frame, ("tray", tray), "slide", "prismatic", "0 0 0", "0 0 1", f"{d * 0.7:.3g}")


def lidded(name, w, h, d, t, lid_t, open_rad, walls=True):
    """A body with a lid (or screen) hinged along its back top edge, turning up about -x."""
    x, z = w / 2, d / 2
    body = [("bottom", (-x, 0, -z), (x, t if walls else h - lid_t, z))]
    if walls:
        body += [
            ("back", (-x, t, -z), (x, h - lid_t, -z + t)),
            ("front", (-x, t, z - t), (x, h - lid_t, z)),
            ("left", (-x, t, -z + t), (-x + t, h - lid_t, z - t)),
            ("right", (x - t, t, -z + t), (x, h - lid_t, z - t)),
        ]
    lid = [("lid", (-x, -lid_t, 0), (x, 0, d))]
    return robot(name, (w, h, d), body, ("lid", lid), "hinge", "revolute", f"0 {h} {-z}", "-1 0 0", open_rad)


def main():
    os.makedirs(OUT, exist_ok=True)
    models = {
        "fridge": cabinet_like("fridge", 0.75, 1.8, 0.7, 0.04, [0.62, 1.2], 0.05),
        "cabinet": cabinet_like("cabinet", 0.6, 0.8, 0.55, 0.02, [0.4]),
        "microwave": cabinet_like("microwave", 0.5, 0.3, 0.38, 0.02, []),
        "safe": cabinet_like("safe", 0.45, 0.45, 0.45, 0.04, [], 0.05),
        "drawer": drawer("drawer", 0.5, 0.18, 0.5, 0.015),
        "box": lidded("box", 0.35, 0.25, 0.3, 0.015, 0.015, 1.75),
        "laptop": lidded("laptop", 0.34, 0.02, 0.24, 0.012, 0.008, 1.92, walls=False),
    }
    for name, text in models.items():
        with open(os.path.join(OUT, name + ".urdf"), "w") as f:
            f.write(text)


main()
