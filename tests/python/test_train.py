#!/usr/bin/python3
"""Tests of tools/npt/train.py (ctest `train_py_smoke`): on a tiny generated dataset,

  * 2 steps of a small network write model.pt, state.pt and a loss line per epoch;
  * an interrupted run (--max-steps) resumed with --resume ends with the same weights, bit for
    bit, as an uninterrupted one (same batches, same optimiser state), on subsets and on whole
    meshes;
  * the edge loss is 0 for a prediction equal to the identity, and the known value for a mesh
    scaled by 2 (every edge ratio is 2: 3 edges · |2 - 1| = 3 per face);
  * a subset's identity and target points are the same vertices of the two meshes, and its faces
    index corners of real faces;
  * the trainer learns: 200 steps on subsets cut the loss by 8x or more (with the target's points
    shuffled against the identity's, as a broken subset would, it falls only ~3x);
  * --eval-every writes PMDs at full resolution; the benchmark's quick mode prints a ratio;
  * training steps at the default subset size fault memory in at most 1/20 as often once
    train.py has set glibc's allocator (keep_freed_memory) as without it (with glibc's default
    settings: no MALLOC_* or GLIBC_TUNABLES in the environment, no preloaded allocator);
  * `smplsynth check` loads the checkpoint train.py wrote and reports on it;
  * tools/npt/grow.py widens weights without changing the network's output (in PyTorch, and as
    `smplsynth check` scores them), and train.py continues from the wider weights.

usage: test_train.py SMPLSYNTH_BINARY
"""

import csv
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import torch

REPO = Path(__file__).resolve().parents[2]
TRAIN = REPO / "tools" / "npt" / "train.py"
sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(TRAIN.parent))
import train  # noqa: E402
from checks import check, finish, run  # noqa: E402
from grow import grow  # noqa: E402
from npt_model import NPT  # noqa: E402
from subsets import SplitInMemory  # noqa: E402


def train_run(data, out, *extra):
    return run(sys.executable, TRAIN, data, "--out", out, "--widths", "4,8,16", "--batch", "2",
               "--threads", "1", "--save-every", "0", "--print-every", "0", *extra)


def test_edge_loss():
    vertices = torch.tensor([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]])
    faces = torch.tensor([[[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]])
    check(train.edge_loss(vertices, vertices, faces).item() == 0.0, "edge loss 0 for the identity itself")
    check(abs(train.edge_loss(2 * vertices, vertices, faces).item() - 3.0) < 1e-6,
          "edge loss 3 for a mesh scaled by 2")


def test_subsets(data):
    split = SplitInMemory.read(data, "train")
    batch = split.subset_batch([0, 3], 50, torch.Generator().manual_seed(0))
    check(batch["identity"].shape == (2, 150, 3) and batch["pose"].shape == (2, 150, 3)
          and batch["faces"].shape == (2, 50, 3), "subset shapes (B, 3F, 3) and faces (B, F, 3)")
    faces = {tuple(sorted(f)) for f in split.faces.tolist()}
    same, real = True, True
    for b, row in enumerate([0, 3]):
        # Each identity point is one vertex of the whole identity mesh; the target point beside it
        # must be the target mesh's same vertex.
        ids = [(split.identity[row] == p).all(dim=1).nonzero()[0, 0].item() for p in batch["identity"][b]]
        same &= torch.equal(split.target[row][ids], batch["target"][b])
        real &= all(tuple(sorted(ids[k] for k in f)) in faces for f in batch["faces"][b].tolist())
    check(same, "identity and target subsets are the same vertices")
    check(real, "subset faces are faces of the mesh")

    # --aligned 1: every pose point is the identity point's model vertex, in the pose mesh.
    aligned = split.subset_batch([0, 3], 50, torch.Generator().manual_seed(0), aligned=1.0)
    matches = True
    for b, row in enumerate([0, 3]):
        ids = [(split.identity[row] == p).all(dim=1).nonzero()[0, 0].item() for p in aligned["identity"][b]]
        matches &= torch.equal(split.pose[row][ids], aligned["pose"][b])
    check(matches, "aligned items pair pose point k with identity point k's vertex")
    mixed = split.subset_batch(list(range(len(split))) * 8, 50, torch.Generator().manual_seed(1), aligned=0.5)
    ids = [[(split.identity[row] == p).all(dim=1).nonzero()[0, 0].item() for p in mixed["identity"][b][:3]]
           for b, row in enumerate(list(range(len(split))) * 8)]
    same_count = sum(torch.equal(split.pose[row][ids[b]], mixed["pose"][b][:3])
                     for b, row in enumerate(list(range(len(split))) * 8))
    check(4 <= same_count <= 28, f"--aligned 0.5 aligns about half the items ({same_count} of 32)")


def test_learns(data, tmp):
    train_run(data, tmp / "learn", "--epochs", "1000", "--max-steps", "200", "--lr", "2e-3",
              "--edge-weight", "0", "--widths", "8,16,32", "--batch", "4")
    with open(tmp / "learn" / "log.csv") as f:
        rows = list(csv.DictReader(f))
    first, last = float(rows[0]["mse"]), float(rows[-1]["mse"])
    check(first / last >= 8, f"the trainer learns: MSE {first:.4f} -> {last:.4f} in 200 steps")


STEP_FAULTS = """
import resource, sys, torch
sys.path.insert(0, {tools!r})
if {keep}:
    import train  # noqa: F401 (importing it sets glibc's allocator)
from npt_model import NPT
torch.manual_seed(0)
torch.set_num_threads(1)
model = NPT((32, 64, 128))
optimizer = torch.optim.Adam(model.parameters())
def step():
    pose, identity = torch.rand(8, 3, 255), torch.rand(8, 3, 255)
    loss = model(pose, identity).square().mean()
    optimizer.zero_grad()
    loss.backward()
    optimizer.step()
for _ in range(10):
    step()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(60):
    step()
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


def test_keeps_freed_memory():
    """Page faults in 60 steps (after 10 that grow the heap and Adam's state) of the
    widths-32,64,128 network at batch 8 and 255 points (the benchmark's step), with and without
    train.py's allocator setting."""
    faults = {keep: int(run(sys.executable, "-c", STEP_FAULTS.format(tools=str(TRAIN.parent), keep=keep)))
              for keep in (False, True)}
    # Measured: 113,000-155,000 faults in the 60 steps without, 0-915 with (3 runs at once); 20
    # steps after 3 were too few: a fresh-clone CI run saw 14,853 against 777.
    check(faults[False] >= 5000 and 20 * faults[True] <= faults[False],
          f"training steps fault memory in only without keep_freed_memory: {faults}")


def test_grow_keeps_the_function():
    torch.manual_seed(0)
    for maxpool in (False, True):
        small = NPT((4, 8, 16), maxpool)
        for parameter in small.parameters():
            parameter.data.normal_(0.0, 0.3)  # far from the zero init, so every weight matters
        wide = NPT((8, 16, 40), maxpool)
        wide.load_state_dict(grow(small.state_dict(), (8, 16, 40)))
        pose, identity = torch.randn(2, 3, 50), torch.randn(2, 3, 50)
        with torch.no_grad():
            difference = (small(pose, identity) - wide(pose, identity)).abs().max().item()
        check(difference < 1e-5, f"grown network computes the small one's output (maxpool={maxpool}): {difference}")
    try:
        grow(NPT((8, 16, 32)).state_dict(), (4, 16, 32))
        check(False, "grow refuses narrower widths")
    except ValueError:
        pass


def test_grown_weights(binary, data, tmp):
    """grow.py's file scores as its source in `smplsynth check`, and train.py continues from it."""
    grown = tmp / "grown.pt"
    run(sys.executable, TRAIN.parent / "grow.py", tmp / "a" / "model.pt", "--widths", "6,12,24", "--out", grown)
    scores = [json.loads(run(binary, "check", "--weights", weights, "--data", data, "--split", "train",
                             "--json"))["splits"]["train"]["network"]["mean"]
              for weights in (tmp / "a" / "model.pt", grown)]
    check(abs(scores[0] - scores[1]) <= 1e-5 * scores[0], f"smplsynth check scores grown weights as the small ones: {scores}")
    run(sys.executable, TRAIN, data, "--out", tmp / "from-grown", "--widths", "6,12,24", "--batch", "2",
        "--threads", "1", "--epochs", "1", "--init", grown, "--print-every", "0")
    check((tmp / "from-grown" / "model.pt").exists(), "train.py --init trains the grown weights")


def main():
    binary = Path(sys.argv[1])
    test_grow_keeps_the_function()
    test_edge_loss()
    test_keeps_freed_memory()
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

        for how in (["--points", "300"], ["--points", "0"]):
            name = "-".join(how)
            train_run(data, tmp / f"full{name}", "--epochs", "2", *how)
            train_run(data, tmp / f"split{name}", "--epochs", "2", "--max-steps", "3", *how)
            resumed = train_run(data, tmp / f"split{name}", "--epochs", "2", "--resume", *how)
            check("resumed" in resumed and "batch 1" in resumed, f"resumed mid-epoch ({' '.join(how)})")
            full = torch.load(tmp / f"full{name}" / "model.pt")
            split = torch.load(tmp / f"split{name}" / "model.pt")
            check(full.keys() == split.keys() and all(torch.equal(full[k], split[k]) for k in full),
                  f"an interrupted and resumed run ends with the same weights ({' '.join(how)})")
        train_run(data, tmp / "init", "--epochs", "1", "--aligned", "0.5", "--init", tmp / "a" / "model.pt")
        check((tmp / "init" / "model.pt").exists(), "--aligned and --init train")
        train_run(data, tmp / "full", "--epochs", "2", "--eval-every", "2", "--eval-splits", "train")
        with open(tmp / "full" / "eval.csv") as f:
            rows = list(csv.DictReader(f))
        check(len(rows) == 2 and rows[1]["step"] == "4" and float(rows[1]["pmd_train_x1e4"]) > 0,
              f"--eval-every writes eval.csv: {rows}")

        test_subsets(data)
        test_grown_weights(binary, data, tmp)
        more = tmp / "data16"
        run(binary, "generate", "--out", more, "--identities", "3", "--poses", "4", "--triplets", "16", "--quiet")
        test_learns(more, tmp)
        bench = subprocess.run([str(REPO / "tools" / "bench" / "train_vs_baseline.sh"), "--quick"],
                               capture_output=True, text=True, env={**os.environ, "SMPLSYNTH": str(binary)})
        check(bench.returncode == 0 and "ratio=" in bench.stdout and "baseline_triplets_per_s=" in bench.stdout,
              f"tools/bench/train_vs_baseline.sh --quick prints both rates and the ratio {bench.stderr[-500:]}")
        wrong = subprocess.run([sys.executable, TRAIN, data, "--out", tmp / "split--points-300", "--widths", "4,8,32",
                                "--batch", "2", "--resume"], capture_output=True, text=True)
        check(wrong.returncode != 0 and "was trained with" in wrong.stderr,
              f"--resume refuses other settings: {wrong.stderr.strip()}")

        report = json.loads(run(binary, "check", "--weights", tmp / "full" / "model.pt", "--data", data,
                                "--split", "train", "--json"))
        network = report["splits"]["train"]["network"]
        check(report["network"]["widths"].startswith("encoder 3→4→8→16") and network["mean"] > 0,
              f"smplsynth check reads train.py's checkpoint: {report['network']['widths']}")
    finish()


if __name__ == "__main__":
    main()
