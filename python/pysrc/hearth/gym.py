"""gymnasium environments over Hearth's ALFRED-style benchmark (`pip install "./python[gym]"`).

`AlfredEnv(data=DIR, split=S)`: `reset()` starts an episode of a `hearth gen` dataset; `step`
takes `{"action": k, "mask": H×W}` with `k` one of `ACTIONS` (ALFRED's 12 low-level actions and
`Stop`); the reward is the change in the share of goal conditions met; `terminated` on success or
`Stop`; `truncated` at ALFRED's limits (1,000 steps, 10 failed actions). `info` carries what SR,
GC and their path-length-weighted forms are computed from.

`AlfredVectorEnv(data=DIR, split=S, num_envs=N)`: N of them in one process, stepped on native
threads with the GIL released (`gymnasium.vector.VectorEnv`, next-step autoreset).
"""

from __future__ import annotations

import json
import string
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - the message is the point
    raise ImportError(
        "hearth.gym needs gymnasium: pip install gymnasium (or pip install './python[gym]')"
    ) from e

from ._hearth import Dataset, Simulator, step_batch

#: The discrete actions: ALFRED's navigation, its seven interactions, and Stop.
ACTIONS: Tuple[str, ...] = (
    "MoveAhead",
    "RotateLeft",
    "RotateRight",
    "LookUp",
    "LookDown",
    "PickupObject",
    "PutObject",
    "OpenObject",
    "CloseObject",
    "ToggleObjectOn",
    "ToggleObjectOff",
    "SliceObject",
    "Stop",
)
STOP = ACTIONS.index("Stop")
INTERACTIONS = frozenset(range(5, 12))
#: Surround views in MCR-Agent's order.
VIEWS = ("left", "up", "front", "down", "right")
_TEXT = spaces.Text(max_length=4096, charset=string.printable)


def _action_json(k: int) -> str:
    name = ACTIONS[k]
    if k in INTERACTIONS:
        # The target is the mask, filled in by the simulator.
        return json.dumps({"action": name, "target": {"ObjectId": ""}})
    return json.dumps({"action": "Done" if k == STOP else name})


class AlfredEnv(gymnasium.Env):
    """One ALFRED-style episode at a time from a `hearth gen` dataset split.

    Arguments: `data` (dataset folder), `split` (default `valid_seen`), `scenes` (the scenes
    manifest the dataset was made from, default: what it records), `surround` (add the five
    surround views), `privileged` (add depth, instance ids and the metadata JSON: for oracles and
    debugging, never for agents that are scored), `annotation` (`first` or `random`), `width`,
    `height`, `max_steps` (1000), `max_failures` (10), `renderer` (`auto`, `cpu`, `gpu`)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 5}

    def __init__(
        self,
        data: str,
        split: str = "valid_seen",
        *,
        scenes: Optional[str] = None,
        surround: bool = False,
        privileged: bool = False,
        annotation: str = "first",
        width: int = 300,
        height: int = 300,
        max_steps: int = 1000,
        max_failures: int = 10,
        renderer: str = "auto",
        render_mode: Optional[str] = None,
        dataset: Optional[Dataset] = None,
    ):
        if annotation not in ("first", "random"):
            raise ValueError(f"annotation must be 'first' or 'random', not {annotation!r}")
        self.dataset = dataset if dataset is not None else Dataset(data, split, scenes)
        self.split = split
        self.surround = surround
        self.privileged = privileged
        self.annotation = annotation
        self.width, self.height = width, height
        self.max_steps, self.max_failures = max_steps, max_failures
        self.render_mode = render_mode
        self._renderer = renderer
        self._sim: Optional[Simulator] = None
        self.action_space = spaces.Dict(
            {
                "action": spaces.Discrete(len(ACTIONS)),
                "mask": spaces.MultiBinary([height, width]),
            }
        )
        obs: Dict[str, spaces.Space] = {
            "rgb": spaces.Box(0, 255, (height, width, 3), np.uint8),
            "goal": _TEXT,
            "instructions": _TEXT,
        }
        if surround:
            obs["surround"] = spaces.Box(0, 255, (len(VIEWS), height, width, 3), np.uint8)
        if privileged:
            obs["depth"] = spaces.Box(0.0, np.inf, (height, width), np.float32)
            obs["instances"] = spaces.Box(0, np.iinfo(np.uint32).max, (height, width), np.uint32)
            obs["metadata"] = spaces.Text(max_length=1 << 22, charset=string.printable)
        self.observation_space = spaces.Dict(obs)
        self._episode: Dict[str, Any] = {}

    # ------------------------------------------------------------------ gymnasium's API
    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Starts episode `options["index"]`, or one drawn with the env's seeded generator."""
        super().reset(seed=seed)
        options = options or {}
        index = options.get("index")
        if index is None:
            index = int(self.np_random.integers(len(self.dataset)))
        if self._sim is None:
            first = json.loads(_episode_text(self.dataset, index))
            self._sim = Simulator(
                first["scene"]["floor_plan"],
                width=self.width,
                height=self.height,
                renderer=self._renderer,
                scenes=self.dataset.scenes,
            )
        traj = json.loads(self._sim.start_episode(self.dataset, int(index)))
        anns = traj["turk_annotations"]["anns"]
        k = 0 if self.annotation == "first" else int(self.np_random.integers(len(anns)))
        ann = anns[k] if anns else {"task_desc": "", "high_descs": []}
        _, met, total = self._sim.goal_conditions()
        self._episode = {
            "index": int(index),
            "task_id": traj["task_id"],
            "task_type": traj["task_type"],
            "annotation": k,
            "goal": ann["task_desc"],
            "instructions": "\n".join(ann["high_descs"]),
            "expert_steps": len(traj["plan"]["low_actions"]),
            "steps": 0,
            "failures": 0,
            "met": met,
            "total": total,
            "success": False,
            "last_action_success": True,
            "error": "",
        }
        return self._observe(), self._info()

    def step(self, action):
        k = int(action["action"]) if isinstance(action, dict) else int(action)
        if not 0 <= k < len(ACTIONS):
            raise ValueError(f"action {k}: must be 0 to {len(ACTIONS) - 1} ({ACTIONS})")
        mask = _mask_bytes(action, k, self.height, self.width)
        ok, error, _ = self._sim.step(_action_json(k), mask)
        return self._after_step(k, ok, error)

    def render(self):
        if self.render_mode == "rgb_array":
            return self._rgb()
        return None

    def close(self):
        self._sim = None

    # ------------------------------------------------------------------ pieces
    def _after_step(self, k: int, ok: bool, error: Optional[str]):
        e = self._episode
        e["steps"] += 1
        e["last_action_success"] = bool(ok)
        e["error"] = error or ""
        if not ok:
            e["failures"] += 1
        before = e["met"] / max(e["total"], 1)
        success, met, total = self._sim.goal_conditions()
        e["met"], e["total"], e["success"] = met, total, bool(success)
        reward = met / max(total, 1) - before
        terminated = bool(success) or k == STOP
        truncated = not terminated and (
            e["steps"] >= self.max_steps or e["failures"] >= self.max_failures
        )
        return self._observe(), float(reward), terminated, truncated, self._info()

    def _rgb(self) -> np.ndarray:
        w, h, rgb, _, _ = self._sim.frame(False, False)
        return np.frombuffer(rgb, np.uint8).reshape(h, w, 3).copy()

    def _observe(self) -> Dict[str, Any]:
        w, h, rgb, depth, instance = self._sim.frame(self.privileged, self.privileged)
        obs: Dict[str, Any] = {
            "rgb": np.frombuffer(rgb, np.uint8).reshape(h, w, 3).copy(),
            "goal": self._episode["goal"],
            "instructions": self._episode["instructions"],
        }
        if self.surround:
            left, right, up, down = (
                np.frombuffer(v, np.uint8).reshape(h, w, 3) for v in self._sim.surround_rgb()
            )
            obs["surround"] = np.stack([left, up, obs["rgb"], down, right])
        if self.privileged:
            obs["depth"] = np.frombuffer(depth, np.float32).reshape(h, w).copy()
            obs["instances"] = np.frombuffer(instance, np.uint32).reshape(h, w).copy()
            obs["metadata"] = self._sim.observe()
        return obs

    def _info(self) -> Dict[str, Any]:
        e = self._episode
        return {
            "task_id": e["task_id"],
            "task_type": e["task_type"],
            "episode_index": e["index"],
            "annotation": e["annotation"],
            "success": e["success"],
            "goal_conditions_met": e["met"],
            "goal_conditions_total": e["total"],
            "steps": e["steps"],
            "failures": e["failures"],
            "expert_steps": e["expert_steps"],
            "last_action_success": e["last_action_success"],
            "error": e["error"],
        }


def _episode_text(dataset: Dataset, index: int) -> str:
    with open(dataset.path(index), encoding="utf-8") as f:
        return f.read()


def _mask_bytes(action, k: int, h: int, w: int) -> Optional[bytes]:
    if k not in INTERACTIONS:
        return None
    mask = action.get("mask") if isinstance(action, dict) else None
    if mask is None:
        raise ValueError(f"{ACTIONS[k]} needs a mask: step({{'action': {k}, 'mask': H×W}})")
    mask = np.asarray(mask)
    if mask.shape != (h, w):
        raise ValueError(f"the mask is {mask.shape}; the frame is {(h, w)}")
    return (mask != 0).astype(np.uint8).tobytes()


class AlfredVectorEnv(gymnasium.vector.VectorEnv):
    """`num_envs` AlfredEnvs in one process, stepped together on native threads without the GIL.
    Episodes that end are reset on the next `step` (gymnasium's next-step autoreset)."""

    metadata = {"autoreset_mode": gymnasium.vector.AutoresetMode.NEXT_STEP}

    def __init__(self, data: str, split: str = "valid_seen", num_envs: int = 2, **kwargs: Any):
        scenes = kwargs.pop("scenes", None)
        dataset = Dataset(data, split, scenes)
        self.envs = [AlfredEnv(data, split, dataset=dataset, **kwargs) for _ in range(num_envs)]
        self.num_envs = num_envs
        self.single_observation_space = self.envs[0].observation_space
        self.single_action_space = self.envs[0].action_space
        self.observation_space = gymnasium.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self.action_space = gymnasium.vector.utils.batch_space(self.single_action_space, num_envs)
        self._needs_reset = np.zeros(num_envs, bool)

    def reset(self, *, seed=None, options=None):
        seeds = (
            [None] * self.num_envs
            if seed is None
            else ([seed + i for i in range(self.num_envs)] if isinstance(seed, int) else seed)
        )
        results = [env.reset(seed=s, options=options) for env, s in zip(self.envs, seeds)]
        self._needs_reset[:] = False
        return self._batch([r[0] for r in results]), self._infos([r[1] for r in results])

    def step(self, actions):
        kinds = np.asarray(actions["action"]).reshape(self.num_envs)
        masks = actions.get("mask")
        live = [i for i in range(self.num_envs) if not self._needs_reset[i]]
        stepped = {}
        if live:
            sims, jsons, ms = [], [], []
            for i in live:
                env, k = self.envs[i], int(kinds[i])
                sims.append(env._sim)
                jsons.append(_action_json(k))
                one = None if masks is None else {"mask": masks[i]}
                ms.append(_mask_bytes(one, k, env.height, env.width))
            for i, (ok, error, _) in zip(live, step_batch(sims, jsons, ms)):
                stepped[i] = self.envs[i]._after_step(int(kinds[i]), ok, error)
        obs, rewards, terms, truncs, infos = [], [], [], [], []
        for i, env in enumerate(self.envs):
            if self._needs_reset[i]:
                o, info = env.reset()
                r, te, tr = 0.0, False, False
            else:
                o, r, te, tr, info = stepped[i]
            self._needs_reset[i] = te or tr
            obs.append(o)
            rewards.append(r)
            terms.append(te)
            truncs.append(tr)
            infos.append(info)
        return (
            self._batch(obs),
            np.array(rewards, np.float64),
            np.array(terms, bool),
            np.array(truncs, bool),
            self._infos(infos),
        )

    def close_extras(self, **kwargs):
        for env in self.envs:
            env.close()

    def _batch(self, obs: List[dict]):
        return gymnasium.vector.utils.concatenate(
            self.single_observation_space,
            obs,
            gymnasium.vector.utils.create_empty_array(self.single_observation_space, self.num_envs),
        )

    def _infos(self, infos: List[dict]) -> Dict[str, Any]:
        out: Dict[str, Any] = {}
        for i, info in enumerate(infos):
            out = self._add_info(out, info, i)
        return out


gymnasium.register(id="hearth/Alfred-v0", entry_point="hearth.gym:AlfredEnv")

__all__ = ["ACTIONS", "AlfredEnv", "AlfredVectorEnv", "STOP", "VIEWS"]
