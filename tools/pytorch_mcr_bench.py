"""MCR-Agent's master policy of `cargo bench -p agent --bench mcr`, in PyTorch on the CPU.

The same network at the shipped sizes (word embeddings 100, a bidirectional LSTM of 128 per
direction with attention pooling, token attention 128 queried by the decoder's hidden state,
three language-guided dynamic filters over five views of 64 x 7 x 7 features, action embedding
64 with tied logits over 15 entries, object embedding 64, an LSTM cell of 256, subgoal and
progress monitors), trained on the same workload: a batch of 16 sequences of 10 steps and 24
instruction tokens, forward, backward (cross-entropy plus 0.2 x each monitor's squared error)
and Adam; and one inference step (one sequence, the five views' features in, logits out).

    pip install torch==2.9.0
    python3 tools/pytorch_mcr_bench.py [--threads 2]

Prints milliseconds per training step and per inference step (medians of 20).
"""
import statistics
import sys
import time

import torch
from torch import nn
import torch.nn.functional as F

VOCAB, ACTIONS, CLASSES = 500, 15, 119
C, CELLS, VIEWS = 64, 49, 5


class Master(nn.Module):
    def __init__(self, embed=100, lang=128, hidden=256, action=64, obj=64, key=128):
        super().__init__()
        self.embed = nn.Embedding(VOCAB, embed)
        self.lstm = nn.LSTM(embed, lang, batch_first=True, bidirectional=True)
        self.pool = nn.Linear(2 * lang, 1)
        self.key = nn.Linear(2 * lang, key)
        self.query = nn.Linear(hidden, key)
        self.filters = nn.ModuleList([nn.Linear(2 * lang, C) for _ in range(3)])
        self.action_embed = nn.Embedding(ACTIONS, action)
        self.object_embed = nn.Embedding(CLASSES, obj)
        inp = VIEWS * CELLS * 3 + 2 * lang + action + obj
        self.cell = nn.LSTMCell(inp, hidden)
        self.actor = nn.Linear(hidden + inp, action)
        self.subgoal = nn.Linear(hidden + inp, 1)
        self.progress = nn.Linear(hidden + inp, 1)
        self.drop_v, self.drop_h = nn.Dropout(0.3), nn.Dropout(0.3)
        self.hidden, self.key_dim = hidden, key

    def encode(self, tokens):
        states, _ = self.lstm(self.embed(tokens))
        w = torch.softmax(self.pool(states), 1)
        _pooled = (states * w).sum(1)
        return states, self.key(states)

    def step(self, states, keys, h, c, cells, previous, obj):
        b = cells.shape[0]
        q = self.query(h).unsqueeze(2)
        a = torch.softmax((keys @ q).squeeze(2) / self.key_dim ** 0.5, 1)
        lang = (states * a.unsqueeze(2)).sum(1)
        f = torch.stack([torch.tanh(l(lang)) for l in self.filters], 1)
        f = f / (f.norm(dim=2, keepdim=True) + 1e-6)
        vis = (cells @ f.transpose(1, 2) / C ** 0.5).reshape(b, -1)
        x = torch.cat([self.drop_v(vis), lang, self.action_embed(previous), obj], 1)
        h, c = self.cell(x, (h, c))
        ctx = torch.cat([self.drop_h(h), x], 1)
        logits = self.actor(ctx) @ self.action_embed.weight.t()
        return logits, torch.sigmoid(self.subgoal(ctx)), torch.sigmoid(self.progress(ctx)), h, c

    def forward(self, tokens, cells, previous, objects):
        """tokens [B, L]; cells [T, B, 245, C]; previous [T, B]; objects [B]."""
        states, keys = self.encode(tokens)
        b = tokens.shape[0]
        h = torch.zeros(b, self.hidden)
        c = torch.zeros(b, self.hidden)
        obj = self.object_embed(objects)
        outs = []
        for t in range(cells.shape[0]):
            logits, sub, prog, h, c = self.step(states, keys, h, c, cells[t], previous[t], obj)
            outs.append((logits, sub, prog))
        return outs


def main():
    threads = int(sys.argv[sys.argv.index("--threads") + 1]) if "--threads" in sys.argv else 2
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    model = Master()
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    b, t = 16, 10
    tokens = torch.randint(2, VOCAB, (b, 24))
    cells = torch.rand(t, b, VIEWS * CELLS, C)
    previous = torch.zeros(t, b, dtype=torch.long)
    objects = torch.full((b,), 60, dtype=torch.long)
    targets = torch.zeros(t, b, dtype=torch.long)
    targets[-1] = 12
    monitor = torch.linspace(0.1, 1.0, t)

    def train_step():
        outs = model(tokens, cells, previous, objects)
        loss = 0.0
        for k, (logits, sub, prog) in enumerate(outs):
            loss = loss + F.cross_entropy(logits, targets[k], reduction="sum") / (b * t)
            loss = loss + 0.2 * ((sub.squeeze(1) - 0.5) ** 2).sum() / (b * t)
            loss = loss + 0.2 * ((prog.squeeze(1) - monitor[k]) ** 2).sum() / (b * t)
        opt.zero_grad()
        loss.backward()
        opt.step()

    def timed(fn, n=20, warm=3):
        for _ in range(warm):
            fn()
        out = []
        for _ in range(n):
            s = time.perf_counter()
            fn()
            out.append(time.perf_counter() - s)
        return statistics.median(out) * 1e3

    train_ms = timed(train_step)
    model.eval()
    with torch.no_grad():
        states, keys = model.encode(tokens[:1])
        h = torch.zeros(1, model.hidden)
        obj = model.object_embed(objects[:1])
        step_ms = timed(lambda: model.step(states, keys, h, h, cells[0, :1], previous[0, :1], obj))
    print(f"master policy training step, batch 16 x 10 steps: {train_ms:.2f} ms ({16e3 / train_ms:.1f} sequences/s)")
    print(f"master policy inference step (one sequence, its instruction encoded once before): {step_ms:.3f} ms")


if __name__ == "__main__":
    main()
