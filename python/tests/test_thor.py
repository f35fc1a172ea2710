"""hearth.thor.Controller behaves as ai2thor 2.1's does for ALFRED's code."""

import json

import numpy as np
import pytest

from hearth import Dataset
from hearth.thor import Controller

OBJECT_KEYS = {
    "objectId", "objectType", "position", "rotation", "visible", "distance", "pickupable",
    "receptacle", "openable", "toggleable", "sliceable", "isOpen", "isToggled", "isSliced",
    "isDirty", "isCooked", "temperature", "parentReceptacles", "receptacleObjectIds",
    "axisAlignedBoundingBox", "isPickedUp",
}


@pytest.fixture
def controller():
    c = Controller(scene="kitchen_1", width=300, height=300, gridSize=0.25,
                   renderDepthImage=True, renderInstanceSegmentation=True, quality="Low")
    yield c
    c.stop()


def test_event_has_ai2thors_metadata_keys_and_frames(controller):
    e = controller.last_event
    m = e.metadata
    for key in ("lastActionSuccess", "errorMessage", "agent", "objects", "inventoryObjects",
                "actionReturn", "sceneName"):
        assert key in m, key
    assert set(m["agent"]) >= {"position", "rotation", "cameraHorizon"}
    assert m["agent"]["cameraHorizon"] == pytest.approx(30.0)
    for o in m["objects"]:
        assert OBJECT_KEYS <= set(o), OBJECT_KEYS - set(o)
        assert o["objectId"].split("|")[0] == o["objectType"]
    assert e.frame.shape == (300, 300, 3) and e.frame.dtype == np.uint8
    assert e.depth_frame.shape == (300, 300) and e.depth_frame.dtype == np.float32
    # Metres: a kitchen is a few metres across.
    assert 0.3 < float(np.median(e.depth_frame)) < 10.0
    assert e.frame.std() > 5, "the frame shows something"


def test_instance_masks_agree_with_the_segmentation_colours_and_visibility(controller):
    e = controller.last_event
    seg = e.instance_segmentation_frame
    assert seg.shape == (300, 300, 3)
    assert e.instance_masks, "some object is in view"
    for oid, mask in e.instance_masks.items():
        colour = e.object_id_to_color[oid]
        assert e.color_to_object_id[colour] == oid
        assert np.all(seg[mask] == np.array(colour, np.uint8))
    by_id = {o["objectId"]: o for o in e.metadata["objects"]}
    for o in e.metadata["objects"]:
        if o["visible"]:
            assert o["objectId"] in e.instance_masks


def test_step_takes_a_name_a_keyword_or_a_dict(controller):
    a = controller.step("RotateLeft").metadata["agent"]["rotation"]["y"]
    b = controller.step(action="RotateLeft").metadata["agent"]["rotation"]["y"]
    c = controller.step(dict(action="RotateLeft")).metadata["agent"]["rotation"]["y"]
    assert [a, b, c] == [270.0, 180.0, 90.0]


def test_an_action_hearth_lacks_fails_with_a_message_naming_it(controller):
    e = controller.step(dict(action="ThrowObject", moveMagnitude=100))
    assert e.metadata["lastActionSuccess"] is False
    assert "ThrowObject" in e.metadata["errorMessage"]
    e = controller.step(dict(action="MoveAhead", moveMagnitude=0.05))
    assert e.metadata["lastActionSuccess"] is False
    assert "moveMagnitude" in e.metadata["errorMessage"]


def test_teleport_full_and_reachable_positions(controller):
    cells = controller.step(dict(action="GetReachablePositions")).metadata["actionReturn"]
    assert len(cells) > 20 and set(cells[0]) == {"x", "y", "z"}
    target = cells[len(cells) // 2]
    e = controller.step(dict(action="TeleportFull", x=target["x"], y=target["y"], z=target["z"],
                             rotation=dict(x=0, y=180, z=0), horizon=15, standing=True))
    assert e.metadata["lastActionSuccess"], e.metadata["errorMessage"]
    agent = e.metadata["agent"]
    assert agent["position"]["x"] == pytest.approx(target["x"])
    assert agent["position"]["z"] == pytest.approx(target["z"])
    assert agent["rotation"]["y"] == pytest.approx(180.0)
    assert agent["cameraHorizon"] == pytest.approx(15.0)


def test_pickup_and_put_with_receptacle_object_id_as_alfred_sends_it(controller):
    e = controller.last_event
    item = next(o for o in e.metadata["objects"] if o["visible"] and o["pickupable"])
    e = controller.step(dict(action="PickupObject", objectId=item["objectId"], forceAction=True))
    assert e.metadata["lastActionSuccess"], e.metadata["errorMessage"]
    assert e.metadata["inventoryObjects"] == [
        {"objectId": item["objectId"], "objectType": item["objectType"]}
    ]
    table = next(o for o in e.metadata["objects"] if o["objectType"] == "DiningTable")
    e = controller.step(dict(action="PutObject", objectId=item["objectId"],
                             receptacleObjectId=table["objectId"], forceAction=True,
                             placeStationary=True))
    assert e.metadata["lastActionSuccess"], e.metadata["errorMessage"]
    assert e.metadata["inventoryObjects"] == []
    placed = e.get_object(item["objectId"])
    assert table["objectId"] in placed["parentReceptacles"]
    assert item["objectId"] in e.get_object(table["objectId"])["receptacleObjectIds"]


def test_reset_restores_the_scene_and_ids_stay_fixed(controller):
    first = controller.last_event.metadata
    item = next(o for o in first["objects"] if o["visible"] and o["pickupable"])
    controller.step(dict(action="PickupObject", objectId=item["objectId"]))
    moved = controller.step("MoveBack").get_object(item["objectId"])
    assert moved["isPickedUp"]
    again = controller.reset("kitchen_1").metadata
    assert [o["objectId"] for o in again["objects"]] == [o["objectId"] for o in first["objects"]]
    assert again["agent"] == first["agent"]
    assert not again["inventoryObjects"]


def test_same_actions_give_the_same_frames():
    frames = []
    for _ in range(2):
        c = Controller(scene="living_room_1")
        for a in ["MoveAhead", "RotateRight", "LookDown", "MoveAhead"]:
            c.step(a)
        frames.append(c.last_event.frame.copy())
    assert np.array_equal(frames[0], frames[1])


def test_alfred_restore_scene_and_expert_replay_succeed(dataset_dir):
    """What ALFRED's replay scripts do: reset, restore poses and toggles, teleport to the
    init_action, then send every low-level api_action."""
    data = Dataset(str(dataset_dir), "valid_seen")
    for index in range(len(data)):
        traj = json.load(open(data.path(index)))
        c = Controller(width=300, height=300)
        c.reset(traj["scene"]["floor_plan"])
        c.step(dict(action="Initialize", gridSize=0.25, cameraY=0.675, renderImage=True,
                    renderDepthImage=True, renderClassImage=False, renderObjectImage=True,
                    visibility_distance=1.5, makeAgentsVisible=False))
        e = c.step(dict(action="SetObjectPoses", objectPoses=traj["scene"]["object_poses"]))
        assert e.metadata["lastActionSuccess"], e.metadata["errorMessage"]
        e = c.step(dict(action="SetObjectToggles", objectToggles=traj["scene"]["object_toggles"]))
        assert e.metadata["lastActionSuccess"], e.metadata["errorMessage"]
        e = c.step(dict(traj["scene"]["init_action"]))
        assert e.metadata["lastActionSuccess"], e.metadata["errorMessage"]
        for k, low in enumerate(traj["plan"]["low_actions"]):
            e = c.step(dict(low["api_action"]))
            assert e.metadata["lastActionSuccess"], (traj["task_id"], k, e.metadata["errorMessage"])


def test_set_object_poses_that_would_move_an_object_fails_naming_it(controller):
    o = next(o for o in controller.last_event.metadata["objects"] if o["pickupable"])
    pose = {"objectName": o["name"], "position": {**o["position"], "x": o["position"]["x"] + 1},
            "rotation": o["rotation"]}
    e = controller.step(dict(action="SetObjectPoses", objectPoses=[pose]))
    assert not e.metadata["lastActionSuccess"]
    assert o["name"] in e.metadata["errorMessage"]


def test_bounding_boxes_hold_the_object_and_class_masks_join_its_type(controller):
    e = controller.last_event
    for o in e.metadata["objects"]:
        box = o["axisAlignedBoundingBox"]
        c, size = box["center"], box["size"]
        for k in "xz":
            assert abs(o["position"][k] - c[k]) <= 1e-5
            assert size[k] > 0
        assert len(box["cornerPoints"]) == 8
    types = {o["objectId"]: o["objectType"] for o in e.metadata["objects"]}
    for oid, mask in e.instance_masks.items():
        assert np.all(e.class_masks[types[oid]][mask])
    assert e.class_segmentation_frame.shape == (300, 300, 3)


def test_depth_and_instances_are_off_unless_asked_for_as_in_ai2thor():
    c = Controller(scene="kitchen_1")
    e = c.step("MoveAhead")
    assert e.depth_frame is None and e.instance_masks == {}
    assert e.instance_segmentation_frame is None
    # ALFRED's Initialize: class images off, object images on, depth on.
    e = c.step(dict(action="Initialize", renderDepthImage=True, renderClassImage=False,
                    renderObjectImage=True))
    assert e.depth_frame is not None and e.instance_masks


def test_bad_input_raises_python_exceptions_or_fails_the_event():
    with pytest.raises(ValueError, match="no scene"):
        Controller(scene="no_such_scene")
    c = Controller(scene="kitchen_1")
    with pytest.raises(ValueError, match="action name"):
        c.step(dict(action=5))
    e = c.step(dict(action="PickupObject"))
    assert not e.metadata["lastActionSuccess"] and "objectId" in e.metadata["errorMessage"]
    e = c.step(dict(action="PickupObject", objectId="Nothing|+00.00|+00.00|+00.00"))
    assert not e.metadata["lastActionSuccess"] and e.metadata["errorMessage"]
    e = c.step(dict(action="TeleportFull", x=100.0, z=100.0, rotation=0, horizon=0))
    assert not e.metadata["lastActionSuccess"] and e.metadata["errorMessage"]
    with pytest.raises((ValueError, TypeError)):
        c.step(dict(action="TeleportFull", x="far", z=0))
    assert c.step("MoveBack").metadata["lastActionSuccess"] in (True, False)
