#!/usr/bin/python3
"""Smoke test of tools/npt/train.py (ctest `train_py_smoke`): on a tiny generated dataset,

  * 2 steps of a small network write model.pt, state.pt and a loss line per epoch;
  * an interrupted run (--max-steps) resumed with --resume ends with the same weights, bit for
    bit, as an uninterrupted one (same batches, same optimiser state);
  * the edge loss is 0 for a prediction equal to the identity, and the known value for a mesh
    scaled by 2 (every edge ratio is 2: 3 edges · |2 - 1| = 3 per face);
  * `smplsynth check` loads the checkpoint train.py wrote and reports on it.

usage: test_train.py SMPLSYNTH_BINARY
"""

import csv
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import torch

REPO = Path(__file__).resolve().parents[2]
TRAIN = REPO / "tools" / "npt" / "train.py"
sys.path.insert(0, str(TRAIN.parent))
import train  # noqa: E402

FAILURES = []


def check(condition, message):
    print(("ok   " if condition else "FAIL ") + message)
    if not condition:
        FAILURES.append(message)


def run(*args):
    result = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    if result.returncode != 0:
        print(result.stdout, result.stderr)
        raise SystemExit(f"failed: {' '.join(str(a) for a in args)}")
    return result.stdout


def train_run(data, out, *extra):
    return run(sys.executable, TRAIN, data, "--out", out, "--widths", "4,8,16", "--batch", "2",
               "--threads", "1", "--save-every", "0", "--print-every", "0", *extra)


def test_edge_loss():
    vertices = torch.tensor([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]])
    faces = torch.tensor([[[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]])
    check(train.edge_loss(vertices, vertices, faces).item() == 0.0, "edge loss 0 for the identity itself")
    check(abs(train.edge_loss(2 * vertices, vertices, faces).item() - 3.0) < 1e-6,
          "edge loss 3 for a mesh scaled by 2")


def main():
    binary = Path(sys.argv[1])
    test_edge_loss()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        data = tmp / "data"
        run(binary, "generate", "--out", data, "--identities", "3", "--poses", "4", "--triplets", "4",
            "--quiet")
        # 4 triplets, batch 2: 2 steps an epoch.
        train_run(data, tmp / "a", "--epochs", "1")
        check((tmp / "a" / "model.pt").exists() and (tmp / "a" / "state.pt").exists(),
              "model.pt and state.pt written")
        with open(tmp / "a" / "log.csv") as f:
            rows = list(csv.DictReader(f))
        check(len(rows) == 1 and rows[0]["steps"] == "2" and float(rows[0]["loss"]) > 0,
              f"one loss line per epoch: {rows}")

        train_run(data, tmp / "full", "--epochs", "2")
        train_run(data, tmp / "split", "--epochs", "2", "--max-steps", "3")
        resumed = train_run(data, tmp / "split", "--epochs", "2", "--resume")
        check("resumed" in resumed and "batch 1" in resumed, "resumed mid-epoch")
        full = torch.load(tmp / "full" / "model.pt")
        split = torch.load(tmp / "split" / "model.pt")
        check(full.keys() == split.keys() and all(torch.equal(full[k], split[k]) for k in full),
              "an interrupted and resumed run ends with the same weights as an uninterrupted one")
        wrong = subprocess.run([sys.executable, TRAIN, data, "--out", tmp / "split", "--widths", "4,8,32",
                                "--batch", "2", "--resume"], capture_output=True, text=True)
        check(wrong.returncode != 0 and "was trained with" in wrong.stderr,
              f"--resume refuses other settings: {wrong.stderr.strip()}")

        report = json.loads(run(binary, "check", "--weights", tmp / "full" / "model.pt", "--data", data,
                                "--split", "train", "--json"))
        network = report["splits"]["train"]["network"]
        check(report["network"]["widths"].startswith("encoder 3→4→8→16") and network["mean"] > 0,
              f"smplsynth check reads train.py's checkpoint: {report['network']['widths']}")
    if FAILURES:
        raise SystemExit(f"{len(FAILURES)} check(s) failed")


if __name__ == "__main__":
    main()
