"""A random agent scored on Hearth's benchmark from Python, as `hearth eval --agent random` does
in Rust:

    python python/examples/random_agent.py [--data DIR] [--split valid_unseen] [--episodes 14]

Makes the dataset if the folder has none (`hearth.gen`), evaluates, prints ALFRED's table and
writes `results_random_py.json` beside the dataset.
"""

import argparse
import os

import numpy as np

import hearth

NAVIGATION = ["MoveAhead", "RotateLeft", "RotateRight", "LookUp", "LookDown"]
INTERACTIONS = ["PickupObject", "PutObject", "OpenObject", "CloseObject", "ToggleObjectOn",
                "ToggleObjectOff", "SliceObject"]


class RandomAgent:
    """Uniform over ALFRED's 12 actions; an interaction's mask is a random 60×60 square."""

    name = "random-py"

    def __init__(self, seed: int = 0):
        self.rng = np.random.default_rng(seed)

    def reset(self, episode):
        pass

    def act(self, observation):
        k = self.rng.integers(len(NAVIGATION) + len(INTERACTIONS))
        if k < len(NAVIGATION):
            return NAVIGATION[k]
        h, w = observation["rgb"].shape[:2]
        y, x = self.rng.integers(0, h - 60), self.rng.integers(0, w - 60)
        mask = np.zeros((h, w), bool)
        mask[y:y + 60, x:x + 60] = True
        return {"action": INTERACTIONS[k - len(NAVIGATION)], "mask": mask}


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default="hearth-run/py-data")
    ap.add_argument("--split", default="valid_unseen")
    ap.add_argument("--episodes", type=int, default=14)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    report = hearth.gen(args.split, args.episodes, args.data)
    print(f"dataset: {report['made']} made, {report['already_done']} already there")
    out = os.path.join(args.data, "results_random_py.json")
    r = hearth.eval(RandomAgent(args.seed), args.data, args.split, out=out, verbose=True)
    print(f"SR {r['sr']:.2f}  GC {r['gc']:.2f}  ->  {out}")


if __name__ == "__main__":
    main()
