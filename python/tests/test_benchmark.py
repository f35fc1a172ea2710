"""hearth.gen and hearth.eval: the benchmark from Python, identical to the command line's."""

import filecmp
import json
import subprocess

import numpy as np
import pytest

import hearth
from conftest import hearth_command


class ReplayExpert:
    """The dataset's expert demonstration replayed from Python, each interaction's mask cut from
    the privileged instance ids: the same agent as the command line's `--agent expert`."""

    name = "expert"
    privileged = True

    def reset(self, episode):
        self.actions = episode["demonstration"][episode["start_action"]:]
        self.k = 0

    def act(self, observation):
        if self.k >= len(self.actions):
            return "Stop"
        low = self.actions[self.k]
        self.k += 1
        name = low["action"]["action"]
        if low["object_id"] is None:
            return name
        objects = observation["metadata"]["objects"]
        i = next(j for j, o in enumerate(objects) if o["id"] == low["object_id"])
        return {"action": name, "mask": observation["instances"] == i + 1}


class Walker:
    """Not privileged: walks and turns, tries a pickup through an empty mask, then stops."""

    def reset(self, episode):
        assert "demonstration" not in episode and episode["goal"] and episode["instructions"]
        self.t = 0

    def act(self, observation):
        assert observation["rgb"].shape == (300, 300, 3) and "metadata" not in observation
        self.t += 1
        if self.t > 6:
            return "Stop"
        if self.t == 3:
            return {"action": "PickupObject", "mask": np.zeros((300, 300), bool)}
        return ["MoveAhead", "RotateLeft"][self.t % 2]


def tree_equal(a, b):
    cmp = filecmp.dircmp(a, b)
    if cmp.left_only or cmp.right_only or cmp.diff_files or cmp.funny_files:
        return False
    return all(tree_equal(f"{a}/{d}", f"{b}/{d}") for d in cmp.common_dirs)


def test_gen_from_python_writes_the_command_lines_dataset_byte_for_byte(dataset_dir, tmp_path):
    report = hearth.gen("valid_seen", 7, tmp_path / "py", jobs=2)
    assert report == {"made": 7, "already_done": 0, "failed": []}
    assert tree_equal(dataset_dir, tmp_path / "py")
    again = hearth.gen("valid_seen", 7, tmp_path / "py")
    assert again["made"] == 0 and again["already_done"] == 7


def test_a_python_agent_is_scored_exactly_as_the_rust_one(dataset_dir, tmp_path):
    out = tmp_path / "rust.json"
    subprocess.run(hearth_command() + ["eval", "--agent", "expert", "--data", str(dataset_dir),
                                       "--split", "valid_seen", "--out", str(out)],
                   check=True, capture_output=True)
    rust = json.loads(out.read_text())
    py = hearth.eval(ReplayExpert(), dataset_dir, "valid_seen", out=tmp_path / "py.json")
    assert json.loads((tmp_path / "py.json").read_text()) == py
    assert py["sr"] == 100.0 and py["episodes"] == 7
    for key in ("sr", "gc", "plwsr", "plwgc", "by_task_type", "by_subgoal", "by_scene", "outcomes"):
        assert py[key] == rust[key], key


def test_an_unprivileged_agent_sees_colour_only_and_fails_through_empty_masks(dataset_dir):
    r = hearth.eval(Walker(), dataset_dir, "valid_seen", limit=3, subgoals=False)
    assert r["agent"] == "Walker" and r["episodes"] == 3
    for o in r["outcomes"]:
        # The empty-mask pickup fails; a step into furniture may fail too.
        assert o["steps"] == 6 and o["failures"] >= 1 and not o["success"]


def test_agent_mistakes_raise_python_exceptions(dataset_dir):
    class Raises(Walker):
        def act(self, observation):
            raise KeyError("boom")

    class NamesAnObject(Walker):
        def act(self, observation):
            return {"action": "PickupObject", "objectId": "Mug_1"}

    class WrongMask(Walker):
        def act(self, observation):
            return {"action": "PickupObject", "mask": np.zeros((10, 10))}

    with pytest.raises(KeyError, match="boom"):
        hearth.eval(Raises(), dataset_dir, "valid_seen", limit=1)
    with pytest.raises(ValueError, match="privileged"):
        hearth.eval(NamesAnObject(), dataset_dir, "valid_seen", limit=1)
    with pytest.raises(ValueError, match="mask"):
        hearth.eval(WrongMask(), dataset_dir, "valid_seen", limit=1)
    with pytest.raises(TypeError, match="act"):
        hearth.eval(object(), dataset_dir, "valid_seen", limit=1)
