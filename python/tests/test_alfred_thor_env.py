"""ALFRED's environment code on Hearth, changed only in its import line: a client written for this
test makes the calls ALFRED's `env/thor_env.py` (`ThorEnv`, a Controller subclass) and
`env/tasks.py` make — `reset("FloorPlan%d" % scene_num)`, `Initialize`, `restore_scene` (toggles,
`SetObjectPoses`), the `init_action`, `va_interact` with each low action's mask, the
clean/heat/cool bookkeeping from `receptacleObjectIds` — and judges the final state from the
metadata as ALFRED's task code does. (Our own code making the same calls: none of ALFRED's code
is in the project.)"""

import json

import numpy as np
import pytest

from hearth import Dataset
from hearth.thor import Controller  # ALFRED: from ai2thor.controller import Controller


class ThorEnvClient(Controller):
    """The calls of ALFRED's ThorEnv, in our own words."""

    def __init__(self):
        super().__init__(quality="MediumCloseFitShadows", x_display="0", height=300, width=300,
                         depth_format="Normalized")
        self.cleaned, self.heated, self.cooled = set(), set(), set()

    def reset_scene(self, scene_num):
        super().reset(f"FloorPlan{scene_num}")
        self.step(dict(action="Initialize", gridSize=0.25, cameraY=0.675, renderImage=True,
                       renderDepthImage=True, renderClassImage=False, renderObjectImage=True,
                       visibility_distance=1.5, makeAgentsVisible=False))
        self.cleaned, self.heated, self.cooled = set(), set(), set()

    def restore_scene(self, object_poses, object_toggles, dirty_and_empty):
        self.step(dict(action="Initialize", gridSize=0.25, cameraY=0.675, renderImage=True,
                       renderDepthImage=True, renderClassImage=False, renderObjectImage=True,
                       visibility_distance=1.5, makeAgentsVisible=False))
        if object_toggles:
            self.step(dict(action="SetObjectToggles", objectToggles=object_toggles))
        if dirty_and_empty:
            self.step(dict(action="SetStateOfAllObjects", StateChange="CanBeDirty", forceAction=True))
        return self.step(dict(action="SetObjectPoses", objectPoses=object_poses))

    def thor_step(self, action):
        if action["action"] in ("LookUp", "LookDown"):
            agent = self.last_event.metadata["agent"]
            delta = -15 if action["action"] == "LookUp" else 15
            event = self.step(dict(action="TeleportFull", x=agent["position"]["x"],
                                   y=agent["position"]["y"], z=agent["position"]["z"],
                                   rotation=agent["rotation"]["y"],
                                   horizon=round(agent["cameraHorizon"] + delta, 3),
                                   tempRenderChange=True, renderNormalsImage=False))
        else:
            event = self.step(action)
        self._track_states(action, event)
        return event

    def _of_type(self, t):
        return [o for o in self.last_event.metadata["objects"] if o["objectType"] == t]

    def _track_states(self, action, event):
        """ALFRED's update_states: what is in the sink basin when a faucet turns on is cleaned,
        in the microwave when it turns on is heated, in the fridge when it closes is cooled."""
        if not event.metadata["lastActionSuccess"] or "objectId" not in action:
            return
        oid, name = action["objectId"], action["action"]
        if name == "ToggleObjectOn" and oid.startswith("Faucet"):
            faucet = event.get_object(oid)
            basin = min(self._of_type("SinkBasin"), key=lambda b: sum(
                (b["position"][k] - faucet["position"][k]) ** 2 for k in "xyz"))
            self.cleaned |= set(basin["receptacleObjectIds"] or [])
        if name == "ToggleObjectOn" and oid.startswith("Microwave"):
            self.heated |= set(self._of_type("Microwave")[0]["receptacleObjectIds"] or [])
        if name == "CloseObject" and oid.startswith("Fridge"):
            self.cooled |= set(self._of_type("Fridge")[0]["receptacleObjectIds"] or [])

    def va_interact(self, action, mask):
        """ALFRED's rule: the object (not the held one) whose instance colour covers most of the
        mask; PutObject sends the held object and the receptacle, as ai2thor 2.1 takes them."""
        e = self.last_event
        held = [o["objectId"] for o in e.metadata["inventoryObjects"]]
        colours, counts = np.unique(e.instance_segmentation_frame[mask], axis=0,
                                    return_counts=True)
        ranked = [e.color_to_object_id.get(tuple(int(v) for v in c)) for c in
                  colours[np.argsort(-counts)]]
        target = next(o for o in ranked if o and not o.startswith("Structure|") and o not in held)
        if action == "PutObject":
            step = dict(action="PutObject", objectId=held[0], receptacleObjectId=target,
                        forceAction=True, placeStationary=True)
        else:
            step = dict(action=action, objectId=target, forceAction=True)
        return self.thor_step(step), target


def decompress(runs, h=300, w=300):
    mask = np.zeros(h * w, bool)
    for start, length in runs:
        mask[start:start + length] = True
    return mask.reshape(h, w)


def goal_satisfied(env, p, task_type):
    """The final state judged as ALFRED's task classes judge it, from the metadata."""
    objects = env.last_event.metadata["objects"]
    target = p["object_target"]
    ok_type = (lambda o: o["objectType"] == target + "Sliced") if p["object_sliced"] else (
        lambda o: o["objectType"] == target)
    in_parent = lambda o: any(r.split("|")[0] == p["parent_target"]  # noqa: E731
                              for r in (o["parentReceptacles"] or []))
    candidates = [o for o in objects if ok_type(o)]
    if p["object_sliced"] and not any(o["isSliced"] for o in objects if o["objectType"] == target):
        return False
    if task_type == "look_at_obj_in_light":
        lamps = [o for o in objects if o["objectType"] == p["toggle_target"]]
        held = {o["objectId"] for o in env.last_event.metadata["inventoryObjects"]}
        return any(o["objectId"] in held for o in candidates) and any(
            l["isToggled"] and l["visible"] for l in lamps)
    if task_type == "pick_two_obj_and_place":
        return sum(in_parent(o) for o in candidates) >= 2
    if task_type == "pick_and_place_with_movable_recep":
        mreceps = [o for o in objects if o["objectType"] == p["mrecep_target"] and in_parent(o)]
        return any(o["objectId"] in (m["receptacleObjectIds"] or []) for m in mreceps
                   for o in candidates)
    placed = [o for o in candidates if in_parent(o)]
    tracked = {"pick_clean_then_place_in_recep": env.cleaned,
               "pick_heat_then_place_in_recep": env.heated,
               "pick_cool_then_place_in_recep": env.cooled}.get(task_type)
    if tracked is not None:
        return any(o["objectId"] in tracked for o in placed)
    return bool(placed)


def test_alfreds_thor_env_calls_restore_replay_and_judge_every_task_type(dataset_dir):
    data = Dataset(str(dataset_dir), "valid_seen")
    env = ThorEnvClient()
    env.start(x_display="0", player_screen_height=300, player_screen_width=300)
    judged = set()
    for index in range(len(data)):
        traj = json.load(open(data.path(index)))
        scene = traj["scene"]
        env.reset_scene(scene["scene_num"])
        e = env.restore_scene(scene["object_poses"], scene["object_toggles"],
                              scene["dirty_and_empty"])
        assert e.metadata["lastActionSuccess"], e.metadata["errorMessage"]
        assert e.metadata["sceneName"] == scene["floor_plan"]
        e = env.thor_step(dict(scene["init_action"]))
        assert e.metadata["lastActionSuccess"], e.metadata["errorMessage"]
        for k, low in enumerate(traj["plan"]["low_actions"]):
            name = low["api_action"]["action"]
            args = low["discrete_action"].get("args") or {}
            if "mask" in args:
                e, target = env.va_interact(name, decompress(args["mask"]))
            else:
                e = env.thor_step(dict(low["api_action"]))
            assert e.metadata["lastActionSuccess"], (traj["task_id"], k, e.metadata["errorMessage"])
        assert goal_satisfied(env, traj["pddl_params"], traj["task_type"]), traj["task_id"]
        judged.add(traj["task_type"])
    assert len(judged) == 7


def test_floor_plan_numbers_name_scenes_as_alfred_does():
    c = Controller(scene="FloorPlan1")
    assert c.last_event.metadata["sceneName"] == "kitchen_1"
    for n, room in [(30, "kitchen"), (201, "living_room"), (330, "bedroom"), (430, "bathroom")]:
        name = c.reset(f"FloorPlan{n}").metadata["sceneName"]
        assert room in name, (n, name)
    with pytest.raises(ValueError, match="FloorPlan31"):
        c.reset("FloorPlan31")
