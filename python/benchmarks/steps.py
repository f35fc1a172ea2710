"""Steps per second through the Python package beside the Rust-side figure, in one run:

    python python/benchmarks/steps.py [--scene kitchen_1] [--steps 1000] [--envs 2]

The same navigation cycle as `hearth bench` (which this runs first, through `$HEARTH_BIN` or
`hearth` on PATH, for the Rust figure), CPU rasterizer, 300×300:

1. `hearth bench`: `Env::step` in Rust, a frame drawn every step;
2. `hearth.thor.Controller.step`, an `Event` with the RGB frame as numpy (metadata parsed only
   when read), then the same reading `event.metadata` every step, then also with depth and
   instance frames (`renderDepthImage`, `renderInstanceSegmentation`, as ALFRED sets them);
3. K simulators stepped one after another, then together through `hearth.step_batch`
   (native threads, the GIL released).
"""

import argparse
import json
import os
import shutil
import subprocess
import time

from hearth import Simulator, bundled_scenes_dir, step_batch
from hearth.thor import Controller

# `hearth bench`'s cycle.
CYCLE = ["MoveAhead", "MoveAhead", "RotateRight", "MoveAhead", "LookDown", "LookUp",
         "RotateLeft", "MoveBack"]


def rust_rate(scene: str, steps: int):
    binary = os.environ.get("HEARTH_BIN") or shutil.which("hearth")
    if not binary:
        return None
    path = os.path.join(bundled_scenes_dir(), f"{scene}.ron")
    out = subprocess.run([binary, "bench", "--scene", path, "--steps", str(steps),
                          "--renderer", "cpu"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)["steps_per_s"]


def controller_rate(scene: str, steps: int, read_metadata: bool, buffers: bool = False) -> float:
    c = Controller(scene=scene, renderer="cpu", renderDepthImage=buffers,
                   renderInstanceSegmentation=buffers)
    t = time.perf_counter()
    for k in range(steps):
        e = c.step(CYCLE[k % len(CYCLE)])
        frame = e.frame
        if read_metadata:
            e.metadata["lastActionSuccess"]
    assert frame.shape == (300, 300, 3)
    return steps / (time.perf_counter() - t)


def batch_rates(scene: str, steps: int, envs: int):
    actions = [json.dumps({"action": a}) for a in CYCLE]
    sims = [Simulator(scene, renderer="cpu") for _ in range(envs)]
    t = time.perf_counter()
    for k in range(steps):
        for s in sims:
            s.step(actions[k % len(actions)])
    sequential = steps * envs / (time.perf_counter() - t)
    t = time.perf_counter()
    for k in range(steps):
        step_batch(sims, [actions[k % len(actions)]] * envs)
    batched = steps * envs / (time.perf_counter() - t)
    return sequential, batched


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="kitchen_1")
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--envs", type=int, default=2)
    args = ap.parse_args()
    rust = rust_rate(args.scene, args.steps)
    lazy = controller_rate(args.scene, args.steps, read_metadata=False)
    eager = controller_rate(args.scene, args.steps, read_metadata=True)
    alfred = controller_rate(args.scene, args.steps, read_metadata=True, buffers=True)
    sequential, batched = batch_rates(args.scene, args.steps // 2, args.envs)
    rows = [
        ("hearth bench (Rust)", rust),
        ("Controller.step, RGB frame", lazy),
        ("Controller.step, RGB frame + metadata read", eager),
        ("... + depth and instance frames (ALFRED's)", alfred),
        (f"{args.envs} Simulators, one after another", sequential),
        (f"{args.envs} Simulators, step_batch", batched),
    ]
    print(json.dumps({name: None if v is None else round(v, 1) for name, v in rows}))
    print(f"| {'what':<44} | steps/s |\n|{'-' * 46}|--------:|")
    for name, v in rows:
        print(f"| {name:<44} | {'-' if v is None else f'{v:7.1f}'} |")
    if rust:
        print(f"Controller / Rust: {lazy / rust:.2f} (frame only), {eager / rust:.2f} (with metadata)")
    print(f"step_batch / one after another: {batched / sequential:.2f}x")


if __name__ == "__main__":
    main()
