"""A scripted agent on the AI2-THOR-compatible Controller that acts through masks, as ALFRED's
agents do: it turns and looks around until the instance mask of an object of the wanted type
appears, walks towards it by the mask's place in the view and the depth under it, then turns
that mask into the object's id the way ALFRED's `va_interact` does (the object whose
segmentation colour covers most of the mask) and picks it up.

    python python/examples/scripted_masks.py [--scene kitchen_1] [--type Apple] [--out DIR]

With `--out`, every frame is written as a PNG with the mask drawn over it.
"""

import argparse
import os
from collections import Counter

import numpy as np

from hearth.thor import Controller

#: Where to look next while the wanted type is not in view.
SEARCH = ["RotateRight", "RotateRight", "RotateRight", "RotateRight", "LookDown", "MoveAhead"]
#: Depth under the mask (metres) close enough to reach: ALFRED's reach is 1.5 m from the camera.
REACH_M = 1.3


def object_of_mask(event, mask):
    """ALFRED's rule: the instance colour under most of the mask's pixels, and its object id."""
    colours = Counter(map(tuple, event.instance_segmentation_frame[mask]))
    for colour, _ in colours.most_common():
        oid = event.color_to_object_id.get(colour)
        if oid and not oid.startswith("Structure|"):
            return oid
    return None


def save(event, mask, path):
    import zlib, struct  # a dependency-free PNG writer, for the example only

    img = event.frame.copy()
    if mask is not None:
        img[mask] = (0.5 * img[mask] + [0, 127, 0]).astype(np.uint8)
    h, w, _ = img.shape
    raw = b"".join(b"\x00" + img[y].tobytes() for y in range(h))

    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data))

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="kitchen_1")
    ap.add_argument("--type", default="Apple")
    ap.add_argument("--out", default=None)
    ap.add_argument("--max-steps", type=int, default=60)
    args = ap.parse_args()
    if args.out:
        os.makedirs(args.out, exist_ok=True)
    c = Controller(scene=args.scene, renderInstanceSegmentation=True, renderDepthImage=True)
    event, searched = c.last_event, 0
    for t in range(args.max_steps):
        masks = [m for oid, m in event.instance_masks.items()
                 if oid.split("|")[0] == args.type and m.sum() >= 10]
        mask = max(masks, key=np.sum) if masks else None
        if args.out:
            save(event, mask, os.path.join(args.out, f"{t:03d}.png"))
        if mask is None:
            action = SEARCH[searched % len(SEARCH)]
            searched += 1
            event = c.step(action=action)
            continue
        ys, xs = np.nonzero(mask)
        depth = float(np.median(event.depth_frame[mask]))
        h, w = mask.shape
        if depth <= REACH_M:
            oid = object_of_mask(event, mask)
            event = c.step(dict(action="PickupObject", objectId=oid))
            ok = event.metadata["lastActionSuccess"]
            print(f"step {t}: {args.type} at {depth:.2f} m ({len(xs)} px) -> {oid}: "
                  f"{'picked up' if ok else event.metadata['errorMessage']}")
            if ok:
                print("holding:", event.metadata["inventoryObjects"])
                return 0
        # Walk towards it: sideways while it is off to one side, else ahead; look down as it
        # sinks to the bottom of the view.
        if ys.mean() > 0.8 * h:
            moves = ["LookDown"]
        elif xs.mean() < 0.3 * w:
            moves = ["MoveLeft", "MoveAhead"]
        elif xs.mean() > 0.7 * w:
            moves = ["MoveRight", "MoveAhead"]
        else:
            moves = ["MoveAhead", "MoveLeft", "MoveRight"]
        for action in moves:
            event = c.step(action=action)
            if event.metadata["lastActionSuccess"]:
                break
    print(f"no {args.type} picked up in {args.max_steps} steps")
    return 1


if __name__ == "__main__":
    raise SystemExit(main())
