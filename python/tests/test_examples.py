"""The examples in python/examples run as the README shows them (with small sizes)."""

import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run(script, *args, cwd):
    out = subprocess.run([sys.executable, str(EXAMPLES / script), *args], cwd=cwd,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_random_agent_example(tmp_path):
    out = run("random_agent.py", "--data", str(tmp_path / "d"), "--episodes", "7", cwd=tmp_path)
    assert "SR 0.00" in out and (tmp_path / "d" / "results_random_py.json").is_file()


def test_scripted_mask_agent_example_picks_up_what_it_looks_for(tmp_path):
    out = run("scripted_masks.py", "--type", "Mug", "--out", str(tmp_path / "f"), cwd=tmp_path)
    assert "picked up" in out and "Mug|" in out
    assert any((tmp_path / "f").glob("*.png"))


def test_numpy_imitation_example_beats_the_majority_action_on_its_training_steps(tmp_path):
    out = run("imitation_numpy.py", "--data", str(tmp_path / "d"), "--train", "21", "--valid",
              "7", "--epochs", "150", "--max-steps", "30", cwd=tmp_path)
    rows = {line.split("|")[1].strip(): line.split("|")[2:4] for line in out.splitlines()
            if line.startswith("| ") and "accuracy" not in line}
    majority = next(v for k, v in rows.items() if k.startswith("always"))
    learned = rows["softmax regression"]
    assert float(learned[0]) > float(majority[0])
    assert "closed loop on 7 valid_seen episodes" in out
