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
#: Which buffers an event carries, as AI2-THOR's settings name them (off by default, as there).
_BUFFERS = {
    "renderDepthImage": "depth",
    "renderInstanceSegmentation": "instances",
    "renderObjectImage": "instances",
    "renderClassImage": "instances",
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


def _colour_of(object_id: str) -> Tuple[int, int, int]:
    """A fixed colour per object id (as AI2-THOR's instance segmentation gives one)."""
    h = zlib.crc32(object_id.encode())
    return ((h >> 16) & 0xFF, (h >> 8) & 0xFF, h & 0xFF)


class _Ids:
    """The episode's AI2-THOR ids (entity i is instance i + 1) and Hearth's ids behind them,
    read from the simulator when an id is not known yet (ids only grow within an episode)."""

    def __init__(self, sim: Simulator) -> None:
        self._sim = sim
        self.thor: List[str] = []
        self._to_hearth: Dict[str, str] = {}

    def refresh(self, metadata: Optional[dict] = None) -> None:
        self.thor = self._sim.thor_ids()
        if metadata is not None:
            self._to_hearth = {o["objectId"]: o["name"] for o in metadata["objects"]}

    def to_hearth(self, object_id: str, metadata: dict) -> str:
        if object_id not in self._to_hearth:
            self.refresh(metadata)
        return self._to_hearth.get(object_id, object_id)


class Event:
    """What one `step` returns, with AI2-THOR's fields. Frames are numpy arrays; the instance
    segmentation and masks are computed on first access."""

    def __init__(self, snapshot, action_return: Any, frame_data, ids: _Ids):
        self._snapshot = snapshot
        self._action_return = action_return
        self._metadata: Optional[dict] = None
        self._ids = ids
        self._instance_raw: Optional[np.ndarray] = None
        self._segmentation = None
        if frame_data is None:
            w, h = self.metadata["screenWidth"], self.metadata["screenHeight"]
            self.frame = np.zeros((h, w, 3), np.uint8)
            self.depth_frame = None
        else:
            w, h, rgb, depth, instance = frame_data
            self.frame = np.frombuffer(rgb, np.uint8).reshape(h, w, 3)
            self.depth_frame = (
                None if depth is None else np.frombuffer(depth, np.float32).reshape(h, w)
            )
            if instance is not None:
                self._instance_raw = np.frombuffer(instance, np.uint32).reshape(h, w)

    @property
    def metadata(self) -> dict:
        """AI2-THOR's metadata dict (parsed from the simulator's JSON on first access)."""
        if self._metadata is None:
            self._metadata = json.loads(self._snapshot.json())
            self._metadata["actionReturn"] = self._action_return
        return self._metadata

    @metadata.setter
    def metadata(self, value: dict) -> None:
        self._metadata = value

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
        if i >= len(self._ids.thor):
            self._ids.refresh()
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


class Controller:
    """AI2-THOR's `Controller` over a Hearth scene.

    `Controller(scene="kitchen_1", width=300, height=300, gridSize=0.25, renderDepthImage=True,
    renderInstanceSegmentation=True)`. As in AI2-THOR, depth and instance segmentation are off
    unless asked for (`renderDepthImage`, `renderInstanceSegmentation` or ai2thor 2.1's
    `renderObjectImage`); without them `depth_frame` is `None` and the masks are empty. Settings AI2-THOR has and Hearth does not need (`quality`,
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
        self._buffers = {"depth": False, "instances": False}
        self._seed = int(settings.pop("seed", 0))
        self._scenes = settings.pop("scenes", None)
        self._renderer = settings.pop("renderer", "auto")
        self._apply_settings(settings)
        self._sim: Optional[Simulator] = None
        self._scene = scene or "kitchen_1"
        self.last_event: Optional[Event] = None
        self.last_action: Optional[dict] = None
        self.reset(self._scene)

    def _apply_settings(self, settings: Dict[str, Any]) -> bool:
        """Takes the settings Hearth simulates; returns whether one changed."""
        changed = False
        # Object and class images both come from Hearth's instance buffer: it is drawn when any
        # of the settings given asks for one (ALFRED asks for class images off, objects on).
        for buffer in set(_BUFFERS.values()):
            given = [bool(v) for k, v in settings.items() if _BUFFERS.get(k) == buffer]
            if given:
                self._buffers[buffer] = any(given)
        for key, value in settings.items():
            if key in _BUFFERS:
                continue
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
        else:
            self._sim.reset(scene, self._seed)
        self._scene = scene
        self._ids = _Ids(self._sim)
        return self._observed("Initialize")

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
            hearth_id = self._ids.to_hearth(str(target), self.last_event.metadata)
            action["target"] = {"ObjectId": hearth_id}
        return self._stepped(action, name)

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
            self._ids = _Ids(self._sim)
        return self._observed("Initialize")

    def _do_Pass(self, args: dict) -> Event:
        return self._observed(args["action"])

    _do_NoOp = _do_Pass

    def _do_Done(self, args: dict) -> Event:
        return self._stepped({"action": "Done"}, "Done")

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
        return self._stepped(action, args["action"])

    _do_Teleport = _do_TeleportFull

    def _do_GetReachablePositions(self, args: dict) -> Event:
        y = self.last_event.metadata["agent"]["position"]["y"]
        cells = [{"x": x, "y": y, "z": z} for x, z in self._sim.reachable_positions()]
        return self._observed(args["action"], action_return=cells)

    def _do_SetObjectPoses(self, args: dict) -> Event:
        """Approximated: Hearth does not move objects one by one. When every pose given is where
        this layout, or another layout of the same floor plan, has that object (as for every
        episode of a Hearth dataset restored after `reset("FloorPlanN")`), the scene is now that
        layout; otherwise the action fails, naming an object that is elsewhere."""
        names = {o["objectId"]: o["name"] for o in self.last_event.metadata["objects"]}
        poses = []
        for pose in args.get("objectPoses", []):
            name = str(pose.get("objectName", ""))
            p = pose.get("position", {})
            poses.append((names.get(name, name), float(p.get("x", 0.0)), float(p.get("y", 0.0)),
                          float(p.get("z", 0.0))))
        try:
            layout = self._sim.restore_layout(poses)
        except ValueError as e:
            return self._fail("SetObjectPoses", str(e))
        self._scene = layout
        self._ids = _Ids(self._sim)
        return self._observed("SetObjectPoses")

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
        return self._observed("SetObjectToggles")

    def _do_SetStateOfAllObjects(self, args: dict) -> Event:
        """Approximated: accepted with no effect. ALFRED sends it only for `dirty_and_empty`
        episodes, which Hearth never makes (its scenes author dirtiness; it has no liquids)."""
        return self._observed("SetStateOfAllObjects")

    def _fail(self, name: str, message: str) -> Event:
        return self._observed(name, success=False, error=message)

    # ------------------------------------------------------------------ the event
    def _stepped(self, action: dict, name: str) -> Event:
        """Takes a Hearth action; the event reports it as `name`."""
        return self._event(self._sim.thor_step(json.dumps(action), name), None)

    def _observed(self, name: str, success: bool = True, error: str = "", action_return=None):
        """An event for an action that does not step the world."""
        return self._event(self._sim.thor_observe(name, success, error), action_return)

    def _event(self, snapshot, action_return: Any) -> Event:
        frame = self._sim.frame(self._buffers["depth"], self._buffers["instances"])
        self.last_event = Event(snapshot, action_return, frame, self._ids)
        return self.last_event


__all__ = ["Controller", "Event"]
