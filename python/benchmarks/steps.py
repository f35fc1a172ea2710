"""Steps per second through the Python package, side by side in one run:

    python python/benchmarks/steps.py [--data DIR] [--steps N] [--envs K]

1. `hearth.thor.Controller`: navigation steps with AI2-THOR's metadata built in Python;
2. `hearth.Simulator`: the same steps, metadata left as JSON text;
3. K simulators stepped one after another, then together by `hearth.step_batch` (native
   threads, the GIL released), and the ratio of the two.
"""

import argparse
import json
import time

from hearth import Simulator, step_batch
from hearth.thor import Controller

CYCLE = ["MoveAhead", "RotateLeft", "MoveAhead", "RotateRight", "LookDown", "LookUp"]


def per_second(n, seconds):
    return n / max(seconds, 1e-9)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="kitchen_1")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--envs", type=int, default=2)
    ap.add_argument("--renderer", default="cpu")
    args = ap.parse_args()
    n = args.steps

    c = Controller(scene=args.scene, renderer=args.renderer)
    t = time.perf_counter()
    for k in range(n):
        c.step(CYCLE[k % len(CYCLE)])
    controller = per_second(n, time.perf_counter() - t)

    actions = [json.dumps({"action": a}) for a in CYCLE]
    sims = [Simulator(args.scene, renderer=args.renderer) for _ in range(args.envs)]
    t = time.perf_counter()
    for k in range(n):
        for s in sims:
            s.step(actions[k % len(actions)])
    sequential = per_second(n * args.envs, time.perf_counter() - t)

    t = time.perf_counter()
    for k in range(n):
        step_batch(sims, [actions[k % len(actions)]] * args.envs)
    batched = per_second(n * args.envs, time.perf_counter() - t)

    rows = [
        ("Controller (AI2-THOR metadata)", controller),
        (f"Simulator x{args.envs}, one after another", sequential),
        (f"Simulator x{args.envs}, step_batch", batched),
    ]
    print(json.dumps({name: round(v, 1) for name, v in rows}))
    print(f"| {'what':<40} | steps/s |\n|{'-' * 42}|--------:|")
    for name, v in rows:
        print(f"| {name:<40} | {v:7.1f} |")
    print(f"step_batch / one after another: {batched / sequential:.2f}x")


if __name__ == "__main__":
    main()
