"""The perception networks of `cargo bench -p agent --bench perception`, in PyTorch on the CPU.

The visual encoder (112 px, stride-2 3x3 convolutions 16-32-64-64 with ReLU, then 1x1 heads for
119 class-presence logits and depth) trained in batches of 32, and the mask model (144 px,
encoder 16-32-64 at strides 2, a stride-1 64, two nearest 2x upsamplings joined by the encoder's
maps, decoders 48 and 32, a 1x1 head of 119 classes at 72 x 72) in batches of 16: forward,
backward and Adam per step, on random inputs, as the bench's training steps; and the inference
of each (encoder one view and five, masks one frame's network pass).

    pip install torch==2.9.0
    python3 tools/pytorch_perception_bench.py [--threads 2]

Prints milliseconds per step (median of 20) and frames per second.
"""
import statistics
import sys
import time

import torch
from torch import nn
import torch.nn.functional as F


def conv(i, o, stride=1, relu=True, k=3):
    layers = [nn.Conv2d(i, o, k, stride=stride, padding=k // 2)]
    if relu:
        layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class Encoder(nn.Module):
    def __init__(self, channels=(16, 32, 64, 64)):
        super().__init__()
        layers, c = [], 3
        for o in channels:
            layers.append(conv(c, o, 2))
            c = o
        self.body = nn.Sequential(*layers)
        self.classes = conv(c, 119, relu=False, k=1)
        self.depth = conv(c, 1, relu=False, k=1)

    def forward(self, x):
        f = self.body(x)
        return self.classes(f), torch.sigmoid(self.depth(f))


class Masks(nn.Module):
    def __init__(self):
        super().__init__()
        self.d1, self.d2, self.d3 = conv(3, 16, 2), conv(16, 32, 2), conv(32, 64, 2)
        self.mid = conv(64, 64)
        self.u2, self.u1 = conv(96, 48), conv(64, 32)
        self.head = conv(32, 119, relu=False, k=1)

    def forward(self, x):
        e1 = self.d1(x)
        e2 = self.d2(e1)
        e3 = self.mid(self.d3(e2))
        u2 = self.u2(torch.cat([F.interpolate(e3, scale_factor=2), e2], 1))
        u1 = self.u1(torch.cat([F.interpolate(u2, scale_factor=2), e1], 1))
        return self.head(u1)


def timed(step, n=20):
    for _ in range(3):
        step()
    times = []
    for _ in range(n):
        t = time.perf_counter()
        step()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main():
    threads = int(sys.argv[sys.argv.index("--threads") + 1]) if "--threads" in sys.argv else 2
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    enc, masks = Encoder(), Masks()
    rows = []
    x = torch.randn(32, 3, 112, 112)
    opt = torch.optim.Adam(enc.parameters(), lr=0.001)

    def enc_step():
        logits, depth = enc(x)
        loss = (logits ** 2).mean() + depth.mean()
        opt.zero_grad()
        loss.backward()
        opt.step()

    rows.append(("encoder train step, batch 32", timed(enc_step), 32))
    y = torch.randn(16, 3, 144, 144)
    opt2 = torch.optim.Adam(masks.parameters(), lr=0.001)

    def mask_step():
        loss = -F.log_softmax(masks(y), 1).mean()
        opt2.zero_grad()
        loss.backward()
        opt2.step()

    rows.append(("masks train step, batch 16", timed(mask_step), 16))
    with torch.no_grad():
        for views in (1, 5):
            v = torch.randn(views, 3, 112, 112)
            rows.append((f"encoder, {views} views", timed(lambda: enc.body(v), 50), views))
        f = torch.randn(1, 3, 144, 144)
        rows.append(("masks network, 1 frame", timed(lambda: F.softmax(masks(f), 1), 50), 1))
    print(f"PyTorch {torch.__version__}, {threads} threads")
    print(f"{'what':<32} {'ms':>9} {'frames/s':>10}")
    for name, s, n in rows:
        print(f"{name:<32} {1000 * s:>9.2f} {n / s:>10.1f}")


if __name__ == "__main__":
    main()
