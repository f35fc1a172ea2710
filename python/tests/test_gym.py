"""hearth.gym: gymnasium's checker passes; an expert acting through masks succeeds; limits
truncate; the vector form steps on threads and matches the single environment."""

import json

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

from hearth import Dataset  # noqa: E402
from hearth.gym import ACTIONS, STOP, AlfredEnv, AlfredVectorEnv  # noqa: E402

NAV = {"MoveAhead": 0, "RotateLeft": 1, "RotateRight": 2, "LookUp": 3, "LookDown": 4}


def expert_actions(env, info):
    """The dataset's expert actions as this env's actions, each interaction's mask taken from the
    privileged instance ids (the target's pixels), as ALFRED's expert acts through masks."""
    traj = json.load(open(env.dataset.path(info["episode_index"])))
    for low in traj["plan"]["low_actions"]:
        api = low["api_action"]
        # PutObject names the held object in objectId and the receptacle in receptacleObjectId.
        yield ACTIONS.index(api["action"]), api.get("receptacleObjectId") or api.get("objectId")


def mask_of(obs, object_id):
    objects = json.loads(obs["metadata"])["objects"]
    i = next(k for k, o in enumerate(objects) if o["id"] == object_id)
    return (obs["instances"] == i + 1).astype(np.int8)


def test_gymnasium_check_env_passes(dataset_dir):
    env = AlfredEnv(str(dataset_dir), "valid_seen", surround=True)
    check_env(env, skip_render_check=True)


def test_an_expert_acting_through_masks_succeeds_with_full_reward(dataset_dir):
    env = AlfredEnv(str(dataset_dir), "valid_seen", privileged=True)
    for index in range(len(env.dataset)):
        obs, info = env.reset(options={"index": index})
        assert info["goal_conditions_met"] < info["goal_conditions_total"]
        total, terminated = 0.0, False
        for k, target in expert_actions(env, info):
            action = {"action": k, "mask": np.zeros((300, 300), np.int8)}
            if target is not None:
                action["mask"] = mask_of(obs, target)
            obs, reward, terminated, truncated, info = env.step(action)
            total += reward
            assert info["last_action_success"], (info["task_id"], info["error"])
            assert not truncated
        assert terminated and info["success"], info["task_id"]
        assert total > 0
        assert info["goal_conditions_met"] == info["goal_conditions_total"]
        assert info["steps"] == info["expert_steps"]


def test_reward_sums_to_the_share_of_goal_conditions_gained(dataset_dir):
    env = AlfredEnv(str(dataset_dir), "valid_seen", privileged=True)
    obs, info = env.reset(options={"index": 0})
    start = info["goal_conditions_met"] / info["goal_conditions_total"]
    total = 0.0
    for k, target in expert_actions(env, info):
        mask = mask_of(obs, target) if target else np.zeros((300, 300), np.int8)
        obs, reward, terminated, truncated, info = env.step({"action": k, "mask": mask})
        total += reward
    assert total == pytest.approx(1.0 - start)


def test_stop_terminates_and_failures_truncate_at_alfreds_limit(dataset_dir):
    env = AlfredEnv(str(dataset_dir), "valid_seen")
    env.reset(options={"index": 0})
    *_, terminated, truncated, info = env.step({"action": STOP, "mask": np.zeros((300, 300))})
    assert terminated and not truncated and not info["success"]
    env.reset(options={"index": 0})
    empty = {"action": ACTIONS.index("PickupObject"), "mask": np.zeros((300, 300), np.int8)}
    for n in range(1, 11):
        *_, terminated, truncated, info = env.step(empty)
        assert not info["last_action_success"]
        assert truncated == (n == 10) and not terminated
    assert info["failures"] == 10


def test_seeded_resets_draw_the_same_episodes(dataset_dir):
    a = AlfredEnv(str(dataset_dir), "valid_seen")
    b = AlfredEnv(str(dataset_dir), "valid_seen")
    ids_a = [a.reset(seed=7 if k == 0 else None)[1]["task_id"] for k in range(5)]
    ids_b = [b.reset(seed=7 if k == 0 else None)[1]["task_id"] for k in range(5)]
    assert ids_a == ids_b


def test_the_vector_env_matches_single_envs_and_autoresets(dataset_dir):
    n = 3
    venv = AlfredVectorEnv(str(dataset_dir), "valid_seen", num_envs=n)
    obs, infos = venv.reset(options={"index": 2})
    singles = [AlfredEnv(str(dataset_dir), "valid_seen") for _ in range(n)]
    single_obs = [s.reset(options={"index": 2})[0] for s in singles]
    assert obs["rgb"].shape == (n, 300, 300, 3)
    plan = [[0, 1, 0], [2, 0, 4], [STOP, 3, 1]]
    for row in plan:
        actions = {"action": np.array(row), "mask": np.zeros((n, 300, 300), np.int8)}
        obs, rewards, terms, truncs, infos = venv.step(actions)
        for i, s in enumerate(singles):
            o, r, te, tr, info = s.step({"action": row[i], "mask": np.zeros((300, 300))})
            assert np.array_equal(obs["rgb"][i], o["rgb"])
            assert rewards[i] == r and terms[i] == te
    assert terms[0] and not terms[1]
    # Next-step autoreset: env 0 starts a new episode on the following step.
    obs, rewards, terms, truncs, infos = venv.step(
        {"action": np.zeros(n, int), "mask": np.zeros((n, 300, 300), np.int8)}
    )
    assert infos["steps"][0] == 0 and infos["steps"][1] == 4
    venv.close()


def test_registered_with_gymnasium(dataset_dir):
    env = gymnasium.make("hearth/Alfred-v0", data=str(dataset_dir), split="valid_seen")
    obs, info = env.reset(seed=0)
    assert obs["rgb"].shape == (300, 300, 3) and isinstance(obs["goal"], str) and obs["goal"]


def test_a_dataset_of_ones_own_scenes_runs_without_naming_them_again(tmp_path):
    import shutil

    import hearth

    scenes = tmp_path / "my_scenes"
    scenes.mkdir()
    shutil.copy(hearth.bundled_scenes_dir() / "kitchen_2.ron", scenes / "kitchen_2.ron")
    hearth.gen("all", 2, tmp_path / "d", scenes=scenes)
    data = Dataset(str(tmp_path / "d"), "all")
    assert data.scenes is not None and data.scenes.name == "my_scenes"
    env = AlfredEnv(str(tmp_path / "d"), "all")
    obs, info = env.reset(options={"index": 1})
    assert obs["rgb"].shape == (300, 300, 3) and info["task_id"]
