"""Imitation learning in a few lines of numpy over a `hearth gen` dataset, then the learned
policy scored closed-loop in the simulator with `hearth.eval`:

    python python/examples/imitation_numpy.py [--data DIR] [--train 60] [--valid 14]

1. `hearth.gen` makes `train` and `valid_seen` episodes with frames (`frames.npy` per episode).
2. Each expert step becomes (features, action): a 6×6 colour thumbnail of the frame the expert
   saw, the instructions as a bag of words, and the previous action; the label is one of
   ALFRED's 12 actions.
3. A softmax regression is trained by full-batch gradient descent; accuracy is printed beside
   always predicting the most frequent action.
4. The policy acts in the simulator (interactions aim at the centre of the view) and
   `hearth.eval` reports SR and GC under ALFRED's limits.
"""

import argparse
import json
import os
import re

import numpy as np

import hearth

ACTIONS = ["MoveAhead", "RotateLeft", "RotateRight", "LookUp", "LookDown", "PickupObject",
           "PutObject", "OpenObject", "CloseObject", "ToggleObjectOn", "ToggleObjectOff",
           "SliceObject"]
GRID = 6


def words(text):
    return re.findall(r"[a-z]+", text.lower())


def thumbnail(rgb):
    h, w, _ = rgb.shape
    cells = rgb[: h - h % GRID, : w - w % GRID].reshape(GRID, h // GRID, GRID, w // GRID, 3)
    return cells.mean(axis=(1, 3)).ravel() / 255.0


class Features:
    def __init__(self, vocab):
        self.vocab = {w: i for i, w in enumerate(vocab)}
        self.size = GRID * GRID * 3 + len(vocab) + len(ACTIONS) + 1

    def __call__(self, rgb, instructions, previous):
        bow = np.zeros(len(self.vocab))
        for w in words(" ".join(instructions)):
            if w in self.vocab:
                bow[self.vocab[w]] = 1.0
        prev = np.zeros(len(ACTIONS) + 1)
        prev[previous] = 1.0  # len(ACTIONS) = start of the episode
        return np.concatenate([thumbnail(rgb), bow, prev])


def episodes(data, split):
    ds = hearth.Dataset(data, split)
    for i in range(len(ds)):
        path = ds.path(i)
        traj = json.load(open(path))
        frames = np.load(os.path.join(os.path.dirname(path), "frames.npy"))
        yield traj, frames


def examples(data, split, features):
    xs, ys = [], []
    for traj, frames in episodes(data, split):
        instructions = traj["turk_annotations"]["anns"][0]["high_descs"]
        previous = len(ACTIONS)
        for k, low in enumerate(traj["plan"]["low_actions"]):
            label = ACTIONS.index(low["api_action"]["action"])
            xs.append(features(frames[k], instructions, previous))
            ys.append(label)
            previous = label
    return np.array(xs), np.array(ys)


def train(x, y, epochs, lr=0.05, l2=1e-3, seed=0):
    """Softmax regression on standardised features, full-batch gradient descent with momentum.
    Returns (w, b) acting on raw features."""
    mean, std = x.mean(axis=0), x.std(axis=0) + 1e-6
    z = (x - mean) / std
    rng = np.random.default_rng(seed)
    w = rng.normal(0, 0.01, (x.shape[1], len(ACTIONS)))
    b = np.zeros(len(ACTIONS))
    vw, vb = np.zeros_like(w), np.zeros_like(b)
    onehot = np.eye(len(ACTIONS))[y]
    for _ in range(epochs):
        logits = z @ w + b
        p = np.exp(logits - logits.max(axis=1, keepdims=True))
        p /= p.sum(axis=1, keepdims=True)
        g = (p - onehot) / len(z)
        vw = 0.9 * vw + z.T @ g + l2 * w
        vb = 0.9 * vb + g.sum(axis=0)
        w -= lr * vw
        b -= lr * vb
    # Fold the standardisation into the weights.
    return w / std[:, None], b - (mean / std) @ w


class LearnedAgent:
    name = "numpy-imitation"

    def __init__(self, features, w, b):
        self.features, self.w, self.b = features, w, b

    def reset(self, episode):
        self.instructions = episode["instructions"]
        self.previous = len(ACTIONS)

    def act(self, observation):
        x = self.features(observation["rgb"], self.instructions, self.previous)
        k = int(np.argmax(x @ self.w + self.b))
        self.previous = k
        if k < 5:
            return ACTIONS[k]
        h, w = observation["rgb"].shape[:2]
        mask = np.zeros((h, w), bool)
        mask[h // 3: 2 * h // 3, w // 3: 2 * w // 3] = True
        return {"action": ACTIONS[k], "mask": mask}


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default="hearth-run/py-frames")
    ap.add_argument("--train", type=int, default=60)
    ap.add_argument("--valid", type=int, default=14)
    ap.add_argument("--epochs", type=int, default=300)
    ap.add_argument("--max-steps", type=int, default=100)
    args = ap.parse_args()
    hearth.gen("train", args.train, args.data, frames=True)
    hearth.gen("valid_seen", args.valid, args.data, frames=True)
    counts = {}
    for traj, _ in episodes(args.data, "train"):
        for w in words(" ".join(traj["turk_annotations"]["anns"][0]["high_descs"])):
            counts[w] = counts.get(w, 0) + 1
    features = Features(sorted(w for w, n in counts.items() if n >= 2))
    x, y = examples(args.data, "train", features)
    vx, vy = examples(args.data, "valid_seen", features)
    w, b = train(x, y, args.epochs)
    majority = np.bincount(y, minlength=len(ACTIONS)).argmax()
    accuracy = lambda xs, ys: float(np.mean(np.argmax(xs @ w + b, axis=1) == ys))  # noqa: E731
    print(f"{len(x)} training steps, {len(vx)} held-out steps, {features.size} features")
    print(f"| predictor | train accuracy | valid_seen accuracy |\n|---|---:|---:|")
    print(f"| always {ACTIONS[majority]} | {np.mean(y == majority):.3f} | {np.mean(vy == majority):.3f} |")
    print(f"| softmax regression | {accuracy(x, y):.3f} | {accuracy(vx, vy):.3f} |")
    r = hearth.eval(LearnedAgent(features, w, b), args.data, "valid_seen", subgoals=False,
                    max_steps=args.max_steps)
    print(f"closed loop on {r['episodes']} valid_seen episodes: SR {r['sr']:.2f}, GC {r['gc']:.2f}")


if __name__ == "__main__":
    main()
