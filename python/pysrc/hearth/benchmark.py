"""The benchmark from Python: `hearth.gen` makes a dataset as `hearth gen` does, and
`hearth.eval` scores any Python agent closed-loop as `hearth eval` scores Rust ones (same episode
loop, ALFRED's limits, per-subgoal runs, metrics and results file).

An agent is any object with `reset(episode)` and `act(observation)`; optional attributes `name`,
`privileged` (it is then given the demonstration, depth, instance ids and metadata) and
`wants_surround` (the five surround views, MCR-Agent's order). See `python/examples/`.

- `episode`: `goal`, `instructions`, `start_subgoal`, `start_action` (0 for whole episodes; the
  subgoal and action the agent takes over at in ALFRED's per-subgoal evaluation), and for
  privileged agents `demonstration` (the expert's actions: `{high_idx, action, object_id}`).
- `observation`: `step`, `last_success`, `rgb` (H×W×3 uint8), `surround` (5×H×W×3, with
  `wants_surround`), and for privileged agents `depth` (metres), `instances` (uint32; entity i is
  i + 1, the i-th of `metadata["objects"]`) and `metadata` (Hearth's metadata).
- `act` returns an action name (`"MoveAhead"`, `"RotateLeft"`, ..., `"Stop"`) or
  `{"action": "PickupObject", "mask": H×W}` (privileged agents may give `"objectId"` instead).
"""

from __future__ import annotations

import json
import os
from typing import Any, Optional, Tuple

from ._hearth import Dataset, evaluate, generate


def gen(
    split: str,
    episodes: int,
    out: str,
    *,
    seed: int = 0,
    scenes: Optional[str] = None,
    frames: bool = False,
    surround: bool = False,
    labels: bool = False,
    annotations: int = 3,
    jobs: int = 0,
    shard: Tuple[int, int] = (0, 1),
    allow_fewer: bool = False,
) -> dict:
    """Generates episodes `0..episodes` of `split` into the dataset folder `out` (resuming a
    killed run; `shard=(i, n)` makes only the indices `k` with `k mod n = i`). `frames` adds
    `frames.npy`, `surround` (with `frames`) `surround.npy` (the five views of every frame,
    MCR-Agent's order), `labels` (with `frames`) per-pixel classes and depth. Returns
    `{"made", "already_done", "failed"}`; raises `RuntimeError` when some index has no solvable
    task, unless `allow_fewer`."""
    made, done, failed = generate(
        split, episodes, os.fspath(out), seed=seed,
        scenes=None if scenes is None else os.fspath(scenes), frames=frames, surround=surround,
        labels=labels,
        annotations=annotations, jobs=jobs, shard=tuple(shard),
    )
    report = {"made": made, "already_done": done, "failed": list(failed)}
    if failed and not allow_fewer:
        raise RuntimeError(
            f"{made} episodes made; no solvable task for indices {failed} (each one's reason is "
            f"in {out}/{split}/index/<index>.json); pass allow_fewer=True to accept fewer"
        )
    return report


def eval(  # noqa: A001 - the benchmark's verb, as the command line names it
    agent: Any,
    data: str,
    split: str = "valid_seen",
    *,
    scenes: Optional[str] = None,
    limit: Optional[int] = None,
    annotations: str = "first",
    subgoals: bool = True,
    max_steps: int = 1000,
    max_failures: int = 10,
    out: Optional[str] = None,
    verbose: bool = False,
) -> dict:
    """Evaluates `agent` closed-loop on `split` of the dataset `data` (the first `limit`
    episodes; every annotation its own run with `annotations="all"`; every subgoal too, the
    expert leading up to it, with `subgoals`). Returns the results as `hearth eval --out` writes
    them (SR, GC, PLWSR, PLWGC overall, per task type, scene and subgoal, and every episode's
    outcome); writes them to `out` too; prints the table with `verbose`. An exception the agent
    raises stops the evaluation and is raised here."""
    dataset = Dataset(os.fspath(data), split, None if scenes is None else os.fspath(scenes))
    text, table = evaluate(
        agent, dataset, limit=limit, annotations=annotations, subgoals=subgoals,
        max_steps=max_steps, max_failures=max_failures,
    )
    if out is not None:
        tmp = f"{out}.tmp{os.getpid()}"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, out)
    if verbose:
        print(table, end="")
    return json.loads(text)


__all__ = ["eval", "gen"]
