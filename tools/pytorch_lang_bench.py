"""The same model and workload as `cargo bench --bench lang_train`, in PyTorch on the CPU.

Embeddings (100) -> bidirectional LSTM (128 per direction) -> attention pooling -> linear (8),
one epoch over 640 synthetic instructions of 12 tokens in batches of 64, Adam (lr 0.002).

    pip install torch numpy
    python3 tools/pytorch_lang_bench.py [--checkpoint] [--hidden N]

Prints instructions per second (median of 10 epochs). With --checkpoint each epoch also saves the
model and optimizer state, as the burn side (`hearth`'s `train`) does after every epoch. --hidden
sets the LSTM's units per direction (default 128; the paper's MCR-Agent uses 512), as the bench's
`hidden512` case does.
"""
import os
import statistics
import sys
import tempfile
import time

import torch
from torch import nn


class Classifier(nn.Module):
    def __init__(self, vocab, embed=100, hidden=128, classes=8):
        super().__init__()
        self.embed = nn.Embedding(vocab, embed)
        self.lstm = nn.LSTM(embed, hidden, batch_first=True, bidirectional=True)
        self.attention = nn.Linear(2 * hidden, 1)
        self.head = nn.Linear(2 * hidden, classes)

    def forward(self, tokens):
        states, _ = self.lstm(self.embed(tokens))
        weights = torch.softmax(self.attention(states), dim=1)
        return self.head((states * weights).sum(dim=1))


def main():
    torch.manual_seed(0)
    vocab, n, length, batch = 18, 640, 12, 64
    tokens = torch.randint(2, vocab, (n, length))
    labels = torch.arange(n) % 8
    hidden = int(sys.argv[sys.argv.index("--hidden") + 1]) if "--hidden" in sys.argv else 128
    model = Classifier(vocab, hidden=hidden)
    optim = torch.optim.Adam(model.parameters(), lr=0.002)
    loss_fn = nn.CrossEntropyLoss()
    checkpoint = os.path.join(tempfile.mkdtemp(), "checkpoint.pt") if "--checkpoint" in sys.argv else None
    times = []
    for _ in range(10):
        start = time.perf_counter()
        for i in range(0, n, batch):
            optim.zero_grad()
            loss = loss_fn(model(tokens[i:i + batch]), labels[i:i + batch])
            loss.backward()
            optim.step()
        if checkpoint:
            torch.save({"model": model.state_dict(), "optim": optim.state_dict()}, checkpoint)
        times.append(time.perf_counter() - start)
    t = statistics.median(times)
    what = " with a checkpoint per epoch" if checkpoint else ""
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads, hidden {hidden}{what}: {n / t:.0f} instructions/s ({t * 1000:.1f} ms per epoch)")


if __name__ == "__main__":
    main()
