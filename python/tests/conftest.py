"""Shared fixtures: a small dataset made by the `hearth` binary (`$HEARTH_BIN`, else `hearth` on
PATH, else `cargo run --release`)."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def hearth_command():
    binary = os.environ.get("HEARTH_BIN") or shutil.which("hearth")
    if binary:
        return [binary]
    return ["cargo", "run", "--release", "--quiet", "--manifest-path", str(REPO / "Cargo.toml"), "--"]


@pytest.fixture(scope="session")
def dataset_dir(tmp_path_factory):
    """valid_seen, 7 episodes (one of each task type, in turn), made by `hearth gen`."""
    out = tmp_path_factory.mktemp("data")
    subprocess.run(
        hearth_command()
        + ["gen", "--split", "valid_seen", "--episodes", "7", "--out", str(out), "--jobs", "2"],
        check=True,
        capture_output=True,
    )
    return out
