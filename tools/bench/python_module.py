#!/usr/bin/python3
"""`import smplsynth` against the command and the peers, side by side in one run
(tools/bench/python_vs_cli.sh runs it; docs/performance.md records the figures):

  lbs       Body.forward at batch B from Python vs `smplsynth bench lbs` on the same model file (a
            random model of SMPL size with dense posedirs, written here with numpy), and vs the
            smplx-style PyTorch LBS of tools/bench/torch_lbs.py (its own random model, same sizes)
  triplets  smplsynth.Triplets through examples/torch_triplets.py in a DataLoader vs reading the
            same triplets, generated first, from dataset.h5 through examples/torch_dataset.py (the
            file was just written, so it is read from the page cache: the reader at its best);
            one epoch each, worker start-up included, items centred, no point shuffling, both
            batched by examples/torch_dataset.py's collate_triplets; with the
            goal's 2 workers and, to show what the worker processes' transfers cost, with none;
            and the workers' ceiling: a Dataset of ready-made items of the same size
  transfer  Transfer.run on one 6890-vertex pair vs `smplsynth bench transfer --batch 1`, both
            with the shipped full-width weights (weights/npt-default-body.pt)

Needs PYTHONPATH=build/release/python and the command (SMPLSYNTH, default build/release/smplsynth).
Prints each side's raw figures and the ratios as KEY=VALUE lines.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import smplsynth

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO / "examples"))
SMPLSYNTH = os.environ.get("SMPLSYNTH", str(REPO / "build" / "release" / "smplsynth"))
WEIGHTS = REPO / "weights" / "npt-default-body.pt"
PARENTS = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21]


def command(*args):
    """`smplsynth ARGS` -> its stdout, echoed."""
    print(f"== {SMPLSYNTH} {' '.join(map(str, args))}", flush=True)
    out = subprocess.run([SMPLSYNTH, *map(str, args)], check=True, capture_output=True, text=True).stdout
    print(out, end="", flush=True)
    return out


def value(output, key):
    """The number of the last 'KEY=number' line of some output."""
    lines = [line for line in output.splitlines() if line.startswith(key + "=")]
    return float(lines[-1].split("=", 1)[1])


def write_random_model(path, V=6890, K=10, seed=0):
    """An SMPL-sized model npz like `bench lbs`'s random one: dense posedirs, 4 skinning weights
    per vertex, 8 vertices per joint in J_regressor, F = 2V - 4 faces of valid indices."""
    rng = np.random.default_rng(seed)
    J = len(PARENTS)
    weights = np.zeros((V, J))
    for v in range(V):
        chosen = rng.choice(J, 4, replace=False)
        w = rng.uniform(0.05, 1.0, 4)
        weights[v, chosen] = w / w.sum()
    regressor = np.zeros((J, V))
    for j in range(J):
        w = rng.uniform(0.1, 1.0, 8)
        regressor[j, rng.choice(V, 8, replace=False)] = w / w.sum()
    np.savez(path,
             v_template=(rng.uniform(-0.5, 0.5, (V, 3)) * [0.6, 1.7, 0.3]).astype(np.float32),
             shapedirs=rng.normal(0, 0.01, (V, 3, K)).astype(np.float32),
             posedirs=rng.normal(0, 0.001, (V, 3, 9 * (J - 1))).astype(np.float32),
             J_regressor=regressor.astype(np.float32), weights=weights.astype(np.float32),
             kintree_table=np.array([PARENTS, range(J)], np.int64),
             f=rng.integers(0, V, (2 * V - 4, 3)).astype(np.int64))


def bench_python_forward(body, B, seconds):
    """Body.forward bodies/s; like `bench lbs`: new parameters each call, made outside the timing."""
    rng = np.random.default_rng(0)
    def parameters():
        return dict(betas=rng.uniform(-2, 2, (B, body.num_betas)).astype(np.float32),
                    body_pose=rng.uniform(-0.5, 0.5, (B, 69)).astype(np.float32),
                    global_orient=rng.uniform(-0.5, 0.5, (B, 3)).astype(np.float32),
                    transl=rng.uniform(-1, 1, (B, 3)).astype(np.float32))
    body.forward(**parameters())  # warm-up
    timed, calls = 0.0, 0
    while timed < seconds:
        given = parameters()
        start = time.perf_counter()
        out = body.forward(**given)
        timed += time.perf_counter() - start
        calls += 1
    del out
    print(f"Body.forward: batch {B}, {smplsynth.threads()} threads, {1e3 * timed / calls:.3f} ms per batch over {calls} batches")
    return calls * B / timed


def best_of(rounds, *sides):
    """Each side's best figure over `rounds` rounds, the sides alternating within a round: other
    work on a shared machine only ever slows a side down."""
    figures = [[] for _ in sides]
    for _ in range(rounds):
        for side, measure in zip(figures, sides):
            side.append(measure())
    for k, side in enumerate(figures):
        print(f"  side {k + 1} over {rounds} rounds: {', '.join(f'{x:.4g}' for x in side)}")
    return [max(side) for side in figures]


def bench_lbs(args, tmp):
    model = tmp / "random_smpl.npz"
    write_random_model(model)
    body = smplsynth.Body(model)
    cli, python = best_of(args.rounds, lambda: value(command(
        "bench", "lbs", "--model", model, "--batch", args.batch, "--threads", args.threads,
        "--seconds", args.seconds), "bodies_per_s"), lambda: bench_python_forward(body, args.batch, args.seconds))
    torch_cmd = [sys.executable, str(HERE / "torch_lbs.py"), "--batch", str(args.batch),
                 "--threads", str(args.threads), "--seconds", str(args.seconds)]
    print(f"== {' '.join(torch_cmd)}", flush=True)
    torch_out = subprocess.run(torch_cmd, check=True, capture_output=True, text=True).stdout
    print(torch_out, end="")
    torch = value(torch_out, "bodies_per_s")
    return {"lbs_cli_bodies_per_s": cli, "lbs_python_bodies_per_s": python,
            "lbs_torch_bodies_per_s": torch, "lbs_python_over_cli": python / cli,
            "lbs_python_over_torch": python / torch}


def loader_rate(dataset, workers, batch):
    """Triplets/s of one epoch through a DataLoader, worker start-up included."""
    import torch
    from torch_dataset import collate_triplets
    start = time.perf_counter()
    count = 0
    for item in torch.utils.data.DataLoader(dataset, batch_size=batch, shuffle=True, num_workers=workers,
                                            collate_fn=collate_triplets):
        count += len(item["faces"])
    seconds = time.perf_counter() - start
    print(f"  {type(dataset).__name__}: {count} triplets in {seconds:.2f} s with {workers} workers")
    return count / seconds


class PrebuiltItems:
    """A Dataset whose items cost nothing to make: the same tensors an item of the other two holds
    (3 meshes (V, 3) float32, faces (F, 3) int64 shared by every item, as unshuffled items'
    are), so that its rate is what a DataLoader's workers can hand over at all: the ceiling of
    any dataset with items of this kind (collate_triplets sends shared faces once)."""

    def __init__(self, length, V=6890, F=13776):
        import torch
        self.length, self.vertices = length, torch.zeros(V, 3)
        self.faces = torch.zeros(F, 3, dtype=torch.int64)

    def __len__(self):
        return self.length

    def __getitem__(self, n):
        return {"identity_vertices": self.vertices.clone(), "pose_vertices": self.vertices.clone(),
                "target_vertices": self.vertices.clone(), "faces": self.faces}


def bench_triplets(args, tmp):
    from torch_dataset import SmplsynthTriplets
    from torch_triplets import OnTheFlyTriplets
    plan = dict(triplets=args.triplets, seed=0)
    command("generate", "--out", tmp / "dataset", "--triplets", args.triplets, "--seed", 0,
            "--quiet", "--force")
    results = {}
    # The goal's configuration, then in-process (no workers: no inter-process transfer).
    for workers in (args.workers, 0):
        on_disk, on_the_fly = best_of(
            args.rounds, lambda: loader_rate(SmplsynthTriplets(tmp / "dataset"), workers, 8),
            lambda: loader_rate(OnTheFlyTriplets(**plan), workers, 8))
        results.update({f"triplets_h5_per_s_{workers}_workers": on_disk,
                        f"triplets_python_per_s_{workers}_workers": on_the_fly,
                        f"triplets_python_over_h5_{workers}_workers": on_the_fly / on_disk})
    results["triplets_loader_ceiling_per_s_2_workers"] = max(
        loader_rate(PrebuiltItems(args.triplets), args.workers, 8) for _ in range(args.rounds))
    return results


def bench_transfer(args, tmp):
    network = smplsynth.Transfer(WEIGHTS)
    rng = np.random.default_rng(0)
    half = np.array([0.3, 0.85, 0.15], np.float32)
    identity, pose = (rng.uniform(-half, half, (6890, 3)).astype(np.float32) for _ in range(2))

    def python_pairs_per_s():
        network.run(identity, pose)  # warm-up
        timed, calls = 0.0, 0
        while timed < args.seconds or calls < 2:
            start = time.perf_counter()
            network.run(identity, pose)
            timed += time.perf_counter() - start
            calls += 1
        print(f"Transfer.run: {timed / calls:.4f} s per pair over {calls} pairs")
        return calls / timed

    cli, python = best_of(args.rounds, lambda: 1 / value(command(
        "bench", "transfer", "--weights", WEIGHTS, "--batch", 1, "--threads", args.threads,
        "--seconds", args.seconds), "seconds_per_pair"), python_pairs_per_s)
    return {"transfer_cli_seconds_per_pair": 1 / cli, "transfer_python_seconds_per_pair": 1 / python,
            "transfer_python_over_cli": cli / python}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", default="lbs,triplets,transfer", help="comma-separated parts to run")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--rounds", type=int, default=3, help="rounds of each comparison; the best counts")
    ap.add_argument("--batch", type=int, default=64, help="lbs: bodies per call")
    ap.add_argument("--triplets", type=int, default=1000, help="triplets: the epoch's length")
    ap.add_argument("--workers", type=int, default=2, help="triplets: DataLoader workers")
    args = ap.parse_args()
    smplsynth.set_threads(args.threads)
    parts = {"lbs": bench_lbs, "triplets": bench_triplets, "transfer": bench_transfer}
    results = {}
    print(f"== load before: {os.getloadavg()}")
    with tempfile.TemporaryDirectory(prefix="smplsynth-bench-") as tmp:
        for name in args.only.split(","):
            if name not in parts:
                ap.error(f"--only: unknown part {name!r}; parts are {', '.join(parts)}")
            results.update(parts[name](args, Path(tmp)))
    print(f"== load after: {os.getloadavg()}")
    print("== summary")
    for key, number in results.items():
        print(f"{key}={number:.4g}")


if __name__ == "__main__":
    main()
