"""An AI2-THOR-compatible `Controller` over Hearth, as ALFRED's `env/thor_env.py` and its replay
and evaluation scripts use ai2thor 2.1's: `step(action="MoveAhead")`, `step(dict(action=
"PickupObject", objectId=...))`, `reset(scene)`, `stop()`, and an `Event` with AI2-THOR's
metadata keys, frames and instance masks.

Object ids look like AI2-THOR's, `Type|+x.xx|+y.yy|+z.zz` from where the object was at reset (a
piece that appears later, such as a slice, takes the position where it first appeared); they
stay fixed for the episode. Actions also accept Hearth's own ids (`Mug_1`), which every object's
metadata carries as `name`.

Scenes are named as Hearth names them: a bundled scene (`kitchen_1`), a path to a RON file, or a
split's generated scene (`gen_kitchen_27`). The README's table lists which AI2-THOR actions and
metadata keys are supported, approximated (and how) or absent.
"""

from __future__ import annotations

import json
import math
import zlib
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from ._hearth import Simulator

#: Navigation actions and the AI2-THOR argument that would change their size.
_MOVES = {"MoveAhead", "MoveBack", "MoveLeft", "MoveRight"}
_TURNS = {"RotateLeft", "RotateRight"}
_LOOKS = {"LookUp", "LookDown"}
#: Interactions on one object (`objectId`).
_INTERACTIONS = {
    "PickupObject",
    "OpenObject",
    "CloseObject",
    "ToggleObjectOn",
    "ToggleObjectOff",
    "SliceObject",
}
#: Settings of `Initialize` and of the constructor that change how Hearth simulates.
_SIM_SETTINGS = {
    "gridSize": "grid_size_m",
    "visibilityDistance": "visibility_distance_m",
    "visibility_distance": "visibility_distance_m",
    "fieldOfView": "fov_deg",
    "rotateStepDegrees": "rotate_step_deg",
    "width": "width",
    "height": "height",
}


def _xyz(v) -> Dict[str, float]:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


def _thor_id(object_type: str, position) -> str:
    x, y, z = (float(c) for c in position)
    return f"{object_type}|{x:+06.2f}|{y:+06.2f}|{z:+06.2f}"


def _colour_of(object_id: str) -> Tuple[int, int, int]:
    """A fixed colour per object id (as AI2-THOR's instance segmentation gives one)."""
    h = zlib.crc32(object_id.encode())
    return ((h >> 16) & 0xFF, (h >> 8) & 0xFF, h & 0xFF)


class _Ids:
    """AI2-THOR-style ids for the entities of one episode, both ways."""

    def __init__(self) -> None:
        self.thor: List[str] = []
        self.hearth_to_thor: Dict[str, str] = {}
        self.thor_to_hearth: Dict[str, str] = {}

    def reset(self) -> None:
        self.__init__()

    def update(self, objects: List[dict]) -> None:
        for o in objects[len(self.thor):]:
            tid = _thor_id(o["type"], o["position"])
            while tid in self.thor_to_hearth:  # two objects of a type at one spot
                tid += "'"
            self.thor.append(tid)
            self.hearth_to_thor[o["id"]] = tid
            self.thor_to_hearth[tid] = o["id"]

    def to_hearth(self, object_id: str) -> str:
        return self.thor_to_hearth.get(object_id, object_id)

    def to_thor(self, hearth_id: str) -> str:
        return self.hearth_to_thor.get(hearth_id, hearth_id)


class Event:
    """What one `step` returns, with AI2-THOR's fields. Frames are numpy arrays; the instance
    segmentation and masks are computed on first access."""

    def __init__(self, metadata: dict, frame_data, ids: _Ids, removed: List[bool]):
        self.metadata = metadata
        self._ids = ids
        self._removed = removed
        self._instance_raw: Optional[np.ndarray] = None
        self._segmentation = None
        if frame_data is None:
            w, h = metadata["screenWidth"], metadata["screenHeight"]
            self.frame = np.zeros((h, w, 3), np.uint8)
            self.depth_frame = None
        else:
            w, h, rgb, depth, instance = frame_data
            self.frame = np.frombuffer(rgb, np.uint8).reshape(h, w, 3)
            self.depth_frame = np.frombuffer(depth, np.float32).reshape(h, w)
            self._instance_raw = np.frombuffer(instance, np.uint32).reshape(h, w)

    # AI2-THOR's names for the same arrays.
    @property
    def cv2img(self) -> np.ndarray:
        return self.frame[:, :, ::-1]

    @property
    def pose(self) -> Tuple[int, int, int, int]:
        a = self.metadata["agent"]
        return (
            int(a["position"]["x"] * 100),
            int(a["position"]["z"] * 100),
            int(a["rotation"]["y"]),
            int(a["cameraHorizon"]),
        )

    def _object_of_raw(self, raw: int) -> Optional[str]:
        if raw == 0:
            return None
        if raw >= 0x8000_0000:
            return f"Structure|{raw - 0x8000_0000}"
        i = raw - 1
        return self._ids.thor[i] if i < len(self._ids.thor) else None

    def _segment(self):
        if self._segmentation is None:
            if self._instance_raw is None:
                self._segmentation = (None, {}, {}, {})
                return self._segmentation
            raws, inverse = np.unique(self._instance_raw, return_inverse=True)
            inverse = inverse.reshape(self._instance_raw.shape)
            lut = np.zeros((len(raws), 3), np.uint8)
            masks, c2o, o2c = {}, {}, {}
            for k, raw in enumerate(raws):
                oid = self._object_of_raw(int(raw))
                if oid is None:
                    continue
                colour = _colour_of(oid)
                lut[k] = colour
                c2o[colour] = oid
                o2c[oid] = colour
                if not oid.startswith("Structure|"):
                    masks[oid] = inverse == k
            self._segmentation = (lut[inverse], masks, c2o, o2c)
        return self._segmentation

    @property
    def instance_segmentation_frame(self) -> Optional[np.ndarray]:
        """H×W×3 uint8: every object (and wall, floor, ceiling) in its own colour."""
        return self._segment()[0]

    @property
    def instance_masks(self) -> Dict[str, np.ndarray]:
        """objectId → H×W bool mask of the objects in view."""
        return self._segment()[1]

    @property
    def color_to_object_id(self) -> Dict[Tuple[int, int, int], str]:
        return self._segment()[2]

    @property
    def object_id_to_color(self) -> Dict[str, Tuple[int, int, int]]:
        return self._segment()[3]

    @property
    def class_masks(self) -> Dict[str, np.ndarray]:
        """objectType → H×W bool mask of every object of that type in view."""
        types = {o["objectId"]: o["objectType"] for o in self.metadata["objects"]}
        out: Dict[str, np.ndarray] = {}
        for oid, m in self.instance_masks.items():
            t = types.get(oid)
            if t is not None:
                out[t] = out[t] | m if t in out else m.copy()
        return out

    @property
    def class_segmentation_frame(self) -> Optional[np.ndarray]:
        """H×W×3 uint8: every object type in its own colour (structure black)."""
        if self._instance_raw is None:
            return None
        out = np.zeros(self._instance_raw.shape + (3,), np.uint8)
        for t, m in self.class_masks.items():
            out[m] = _colour_of(t)
        return out

    @property
    def instance_detections2D(self) -> Dict[str, np.ndarray]:
        """objectId → [x1, y1, x2, y2] pixel box of its mask."""
        boxes = {}
        for oid, m in self.instance_masks.items():
            ys, xs = np.nonzero(m)
            boxes[oid] = np.array([xs.min(), ys.min(), xs.max(), ys.max()])
        return boxes

    def get_object(self, object_id: str) -> Optional[dict]:
        for o in self.metadata["objects"]:
            if o["objectId"] == object_id or o["name"] == object_id:
                return o
        return None


def _aabb(position, size, yaw_deg: float):
    """The world-axis box around Hearth's box (bottom-face centre `position`, `size` in the
    object's frame, turned by `yaw_deg` about the vertical)."""
    c, s = abs(math.cos(math.radians(yaw_deg))), abs(math.sin(math.radians(yaw_deg)))
    half_x = (size[0] * c + size[2] * s) / 2
    half_z = (size[0] * s + size[2] * c) / 2
    lo = [position[0] - half_x, position[1], position[2] - half_z]
    hi = [position[0] + half_x, position[1] + size[1], position[2] + half_z]
    return lo, hi


def _object_metadata(o: dict, ids: _Ids) -> dict:
    """One object's metadata under AI2-THOR's keys."""
    s = o["state"]
    lo, hi = _aabb(o["position"], o["size_m"], o["rotation_deg"])
    corners = [
        [x, y, z] for x in (hi[0], lo[0]) for y in (hi[1], lo[1]) for z in (hi[2], lo[2])
    ]
    pos = o["position"]
    parents = [ids.to_thor(p) for p in o["parent_receptacles"]]
    contents = [ids.to_thor(c) for c in o["receptacle_object_ids"]]
    return {
        "objectId": ids.to_thor(o["id"]),
        "objectType": o["type"],
        "name": o["id"],
        "position": _xyz(pos),
        "rotation": {"x": 0.0, "y": float(o["rotation_deg"]), "z": 0.0},
        "visible": bool(o["visible"]) if o["visible"] is not None else False,
        "distance": float(o["distance_m"]),
        "pickupable": o["pickupable"],
        "receptacle": o["receptacle"],
        "openable": o["openable"],
        "toggleable": o["toggleable"],
        "sliceable": o["sliceable"],
        "moveable": o["pickupable"],
        "isOpen": s["is_open"],
        "isToggled": s["is_on"],
        "isSliced": s["is_sliced"],
        "isDirty": s["is_dirty"],
        "isCooked": s["was_heated"],
        "isPickedUp": s["is_picked_up"],
        "temperature": s["temperature"],
        "isFilledWithLiquid": False,
        "isBroken": False,
        "parentReceptacles": parents or None,
        "receptacleObjectIds": contents if o["receptacle"] else None,
        "axisAlignedBoundingBox": {
            "cornerPoints": corners,
            "center": _xyz([(a + b) / 2 for a, b in zip(lo, hi)]),
            "size": _xyz([b - a for a, b in zip(lo, hi)]),
        },
    }


class Controller:
    """AI2-THOR's `Controller` over a Hearth scene.

    `Controller(scene="kitchen_1", width=300, height=300, gridSize=0.25, renderDepthImage=True,
    renderInstanceSegmentation=True)`. Settings AI2-THOR has and Hearth does not need (`quality`,
    `x_display`, `headless`, `platform`, `depth_format`, ...) are accepted and listed in
    `ignored_settings`. Hearth's own: `seed` (episode seed, default 0), `scenes` (a splits
    manifest for split scene ids), `renderer` (`auto`, `cpu`, `gpu`)."""

    def __init__(self, scene: Optional[str] = None, **settings: Any):
        self._settings = {
            "width": 300,
            "height": 300,
            "grid_size_m": 0.25,
            "fov_deg": 90.0,
            "rotate_step_deg": 90.0,
            "visibility_distance_m": 1.5,
        }
        self.ignored_settings: Dict[str, Any] = {}
        self._seed = int(settings.pop("seed", 0))
        self._scenes = settings.pop("scenes", None)
        self._renderer = settings.pop("renderer", "auto")
        self._apply_settings(settings)
        self._ids = _Ids()
        self._sim: Optional[Simulator] = None
        self._scene = scene or "kitchen_1"
        self.last_event: Optional[Event] = None
        self.last_action: Optional[dict] = None
        self.reset(self._scene)

    def _apply_settings(self, settings: Dict[str, Any]) -> bool:
        """Takes the settings Hearth simulates; returns whether one changed."""
        changed = False
        for key, value in settings.items():
            if key in _SIM_SETTINGS:
                name = _SIM_SETTINGS[key]
                value = int(value) if name in ("width", "height") else float(value)
                if self._settings[name] != value:
                    self._settings[name] = value
                    changed = True
            elif key not in ("action",):
                self.ignored_settings[key] = value
        return changed

    def _make_sim(self, scene: str) -> Simulator:
        return Simulator(
            scene,
            width=self._settings["width"],
            height=self._settings["height"],
            fov_deg=self._settings["fov_deg"],
            grid_size_m=self._settings["grid_size_m"],
            rotate_step_deg=self._settings["rotate_step_deg"],
            visibility_distance_m=self._settings["visibility_distance_m"],
            renderer=self._renderer,
            seed=self._seed,
            scenes=self._scenes,
        )

    # ------------------------------------------------------------------ AI2-THOR's API
    def start(self, *args: Any, **kwargs: Any) -> None:
        """ai2thor 2.1 started a Unity process here; Hearth runs in-process (no-op)."""

    def stop(self) -> None:
        """Releases the simulator."""
        self._sim = None

    def reset(self, scene: Optional[str] = None, **settings: Any) -> Event:
        """Loads `scene` (default: the current one) in its initial state."""
        changed = self._apply_settings(settings)
        scene = scene or self._scene
        if self._sim is None or changed:
            self._sim = self._make_sim(scene)
            raw = self._sim.observe()
        else:
            raw = self._sim.reset(scene, self._seed)
            raw = self._sim.observe()
        self._scene = scene
        self._ids.reset()
        return self._event(json.loads(raw), True, "", "Initialize", None)

    def step(self, action: Any = None, **kwargs: Any) -> Event:
        """One action: `step("MoveAhead")`, `step(action="MoveAhead")` or
        `step(dict(action="PickupObject", objectId=...))`."""
        if isinstance(action, dict):
            args = dict(action)
            args.update(kwargs)
        else:
            args = dict(kwargs)
            if action is not None:
                args["action"] = action
        name = args.get("action")
        if not isinstance(name, str):
            raise ValueError(f"step needs an action name, got {args!r}")
        self.last_action = args
        handler = getattr(self, f"_do_{name}", None)
        if handler is not None:
            return handler(args)
        if name in _MOVES | _TURNS | _LOOKS | _INTERACTIONS | {"PutObject"}:
            return self._hearth_step(args)
        return self._fail(name, f"Invalid action: {name} (Hearth does not implement it)")

    # ------------------------------------------------------------------ actions
    def _hearth_step(self, args: dict) -> Event:
        name = args["action"]
        problem = self._size_problem(args)
        if problem:
            return self._fail(name, problem)
        action: Dict[str, Any] = {"action": name}
        if name in _INTERACTIONS or name == "PutObject":
            target = args.get("receptacleObjectId") if name == "PutObject" else None
            target = target or args.get("objectId")
            if not target:
                return self._fail(name, f"{name} needs an objectId")
            action["target"] = {"ObjectId": self._ids.to_hearth(str(target))}
        ok, error, raw = self._sim.step(json.dumps(action))
        return self._event(json.loads(raw), ok, error or "", name, None)

    def _size_problem(self, args: dict) -> Optional[str]:
        """Why a navigation action's size is one Hearth cannot take (it moves by the grid)."""
        name = args["action"]
        s = self._settings
        checks = [
            (_MOVES, "moveMagnitude", s["grid_size_m"]),
            (_TURNS, "degrees", s["rotate_step_deg"]),
            (_LOOKS, "degrees", 15.0),
        ]
        for names, key, step in checks:
            if name in names and key in args and args[key] is not None:
                if abs(float(args[key]) - step) > 1e-4:
                    return (
                        f"{name} {key}={args[key]}: Hearth moves by its fixed step ({step}); "
                        f"use TeleportFull for other poses"
                    )
        return None

    def _do_Initialize(self, args: dict) -> Event:
        settings = {k: v for k, v in args.items() if k != "action"}
        if self._apply_settings(settings):
            self._sim = self._make_sim(self._scene)
            self._ids.reset()
        return self._event(json.loads(self._sim.observe()), True, "", "Initialize", None)

    def _do_Pass(self, args: dict) -> Event:
        return self._event(json.loads(self._sim.observe()), True, "", args["action"], None)

    _do_NoOp = _do_Pass

    def _do_Done(self, args: dict) -> Event:
        ok, error, raw = self._sim.step(json.dumps({"action": "Done"}))
        return self._event(json.loads(raw), ok, error or "", "Done", None)

    def _do_TeleportFull(self, args: dict) -> Event:
        agent = self.last_event.metadata["agent"]
        rotation = args.get("rotation", agent["rotation"]["y"])
        if isinstance(rotation, dict):
            rotation = rotation.get("y", 0.0)
        action = {
            "action": "Teleport",
            "x": float(args.get("x", agent["position"]["x"])),
            "z": float(args.get("z", agent["position"]["z"])),
            "rotation_deg": float(rotation),
            "horizon_deg": float(args.get("horizon", agent["cameraHorizon"])),
        }
        ok, error, raw = self._sim.step(json.dumps(action))
        return self._event(json.loads(raw), ok, error or "", args["action"], None)

    _do_Teleport = _do_TeleportFull

    def _do_GetReachablePositions(self, args: dict) -> Event:
        y = self.last_event.metadata["agent"]["position"]["y"]
        cells = [{"x": x, "y": y, "z": z} for x, z in self._sim.reachable_positions()]
        return self._event(json.loads(self._sim.observe()), True, "", args["action"], cells)

    def _do_SetObjectPoses(self, args: dict) -> Event:
        """Approximated: Hearth's objects stay where the scene put them. Succeeds when every pose
        given is where that object already is (as when replaying Hearth's own datasets), and
        fails naming the first object that would have to move."""
        by_name = {o["name"]: o for o in self.last_event.metadata["objects"]}
        by_id = {o["objectId"]: o for o in self.last_event.metadata["objects"]}
        for pose in args.get("objectPoses", []):
            name = pose.get("objectName", "")
            o = by_name.get(name) or by_id.get(name)
            if o is None:
                return self._fail("SetObjectPoses", f"no object named {name} in this scene")
            p, q = pose.get("position", {}), o["position"]
            d = math.dist([p.get(k, 0.0) for k in "xyz"], [q[k] for k in "xyz"])
            if d > 0.05:
                return self._fail(
                    "SetObjectPoses",
                    f"{name} would move {d:.2f} m: Hearth cannot move objects by API "
                    "(author the pose in the scene file)",
                )
        return self._do_Pass({"action": "SetObjectPoses"})

    def _do_SetObjectToggles(self, args: dict) -> Event:
        """Approximated: Hearth's start states come from the scene file. Succeeds when, for every
        toggle given, an object of that type is already in that state (as when replaying Hearth's
        own datasets, which list one entry per object that starts on)."""
        objects = self.last_event.metadata["objects"]
        for t in args.get("objectToggles", []):
            want = bool(t.get("isOn", False))
            of_type = [o for o in objects if o["objectType"] == t.get("objectType")]
            if not any(o["toggleable"] and o["isToggled"] == want for o in of_type):
                return self._fail(
                    "SetObjectToggles",
                    f"{t.get('objectType')} is not {'on' if want else 'off'}: toggle it with "
                    "ToggleObjectOn/Off (Hearth sets start states in the scene file)",
                )
        return self._do_Pass({"action": "SetObjectToggles"})

    def _do_SetStateOfAllObjects(self, args: dict) -> Event:
        """Approximated: accepted with no effect. ALFRED sends it only for `dirty_and_empty`
        episodes, which Hearth never makes (its scenes author dirtiness; it has no liquids)."""
        return self._do_Pass({"action": "SetStateOfAllObjects"})

    def _fail(self, name: str, message: str) -> Event:
        return self._event(json.loads(self._sim.observe()), False, message, name, None)

    # ------------------------------------------------------------------ the event
    def _event(self, m: dict, ok: bool, error: str, name: str, ret: Any) -> Event:
        self._ids.update(m["objects"])
        removed = self._sim.removed()
        objects = [
            _object_metadata(o, self._ids)
            for o, gone in zip(m["objects"], removed)
            if not gone
        ]
        a = m["agent"]
        held = m["held_object"]
        metadata = {
            "sceneName": m["scene"],
            "lastAction": name,
            "lastActionSuccess": bool(ok),
            "errorMessage": error,
            "actionReturn": ret,
            "agent": {
                "name": "agent",
                "position": _xyz(a["position"]),
                "rotation": {"x": 0.0, "y": float(a["rotation_deg"]), "z": 0.0},
                "cameraHorizon": float(a["horizon_deg"]),
                "isStanding": True,
            },
            "cameraPosition": _xyz(a["camera_position"]),
            "objects": objects,
            "inventoryObjects": (
                []
                if held is None
                else [
                    {
                        "objectId": self._ids.to_thor(held),
                        "objectType": next(
                            (o["type"] for o in m["objects"] if o["id"] == held), ""
                        ),
                    }
                ]
            ),
            "screenWidth": self._settings["width"],
            "screenHeight": self._settings["height"],
            "fov": self._settings["fov_deg"],
            "hearthStep": m["step"],
        }
        self.last_event = Event(metadata, self._sim.frame(), self._ids, removed)
        return self.last_event


__all__ = ["Controller", "Event"]
