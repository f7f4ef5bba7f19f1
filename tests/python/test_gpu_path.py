#!/usr/bin/python3
"""Tests of the GPU path (ctest `gpu_path_py`), run on the CPU:

  * tools/npt/smpl_lbs.py's float32 LBS matches `smplsynth forward` within 1e-5 m (vertices and
    joints) on the tiny model (pose blend shapes, translations) and on the default body;
  * gpu_plan.py's export holds each row's parameters as the dataset stores them, refuses a
    dataset of another model or with pose noise, and the meshes it rebuilds match the stored ones
    within 1e-5 m;
  * whole-mesh batches pair the pose mesh in the model's order (aligned) or shuffled;
  * the state's parts join back to the same bytes, and a stale part of a longer save goes;
  * the full-width network (the trainer's default widths) has 6,054,941 parameters, and its state
    with Adam moments comes back from the device: at most 4 parts of 15 MiB (8 files, 16 MiB each,
    64 MiB in all come back);
  * train_gpu.py in a tiny mode trains, writes the state in parts, and `unpack` gives weights that
    tools/npt/npt_model.py loads and `smplsynth check` scores as train_gpu.py's own evaluation did
    (stored meshes there, rebuilt ones here: within 1e-3 relative);
  * an interrupted run continued with --resume predicts within 1% of what 3 steps move the
    predictions of an uninterrupted one (the moments travel as bfloat16), and so does
    `train.py --resume` on the CPU from the unpacked state, on the stored meshes;
  * with --minutes and no --max-steps the probe fits the schedule to the budget and the command
    ends within it.

usage: test_gpu_path.py SMPLSYNTH_BINARY
"""

import csv
import io
import json
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np
import torch

REPO = Path(__file__).resolve().parents[2]
NPT_TOOLS = REPO / "tools" / "npt"
TRAIN_GPU = NPT_TOOLS / "train_gpu.py"
sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(NPT_TOOLS))
import train_gpu  # noqa: E402
from checks import check, finish, run  # noqa: E402
from gpu_plan import export, read_splits  # noqa: E402
from npt_model import NPT, parameter_count  # noqa: E402
from smpl_lbs import lbs, load_model  # noqa: E402
from subsets import SplitInMemory  # noqa: E402

LBS_TOLERANCE = 1e-5  # metres; float32 against the C++ pass's float32 vertices (measured ~1.4e-6)
torch.set_num_threads(1)


def test_lbs(binary, model_path, params, tmp, what):
    """smpl_lbs against `smplsynth forward` on the bodies of the params npz."""
    run(binary, "forward", "--model", model_path, "--params", params, "--out", tmp / "forward.npz", "--quiet",
        "--threads", "1")
    reference = np.load(tmp / "forward.npz")
    inputs = {k: torch.tensor(v, dtype=torch.float32) for k, v in np.load(params).items()
              if k in ("betas", "pose", "transl")}
    vertices, joints = lbs(load_model(model_path), inputs["betas"], inputs["pose"], inputs["transl"])
    error = max(np.abs(vertices.numpy() - reference["vertices"]).max(),
                np.abs(joints.numpy() - reference["joints"]).max())
    check(error <= LBS_TOLERANCE, f"PyTorch LBS = smplsynth forward on {what}: max error {error:.2e} m")


def random_params(path, bodies):
    generator = np.random.default_rng(7)
    np.savez(path, betas=generator.uniform(-4, 4, (bodies, 10)).astype(np.float32),
             pose=generator.uniform(-1, 1, (bodies, 72)).astype(np.float32),
             transl=generator.uniform(-1, 1, (bodies, 3)).astype(np.float32))


def test_export(binary, data, model, tmp):
    plan = tmp / "plan"
    export([(data, "train")], model, plan)
    arrays = np.load(plan / "plan.npz")
    rows = arrays["train.triplets"]
    with h5py.File(data / "dataset.h5", "r") as f:
        same = all(np.array_equal(arrays["train.betas"][rows[:, r, 0]], f[f"train/{role}/betas"][()]) and
                   np.array_equal(arrays["train.poses"][rows[:, r, 1]], f[f"train/{role}/pose"][()]) and
                   np.array_equal(arrays["train.identity_ids"][rows[:, r, 0]], f[f"train/{role}/index"][:, 0]) and
                   np.array_equal(arrays["train.pose_ids"][rows[:, r, 1]], f[f"train/{role}/index"][:, 1])
                   for r, role in enumerate(("identity", "pose")))
        target = (np.array_equal(arrays["train.identity_ids"][rows[:, 2, 0]], f["train/target/index"][:, 0]) and
                  np.array_equal(arrays["train.pose_ids"][rows[:, 2, 1]], f["train/target/index"][:, 1]))
    check(same and target, "the plan's tables give every row's ids and parameters as the dataset stores them")

    rebuilt = read_splits(plan, ["train"], "cpu")["train"]
    stored = SplitInMemory.read(data, "train")
    error = max((getattr(rebuilt, r) - getattr(stored, r)).abs().max().item() for r in ("identity", "pose", "target"))
    check(error <= LBS_TOLERANCE, f"meshes rebuilt from the plan = the dataset's: max error {error:.2e} m")
    test_whole_batch(rebuilt)

    for what, source, model_path in (("another model", data, REPO / "tests" / "data" / "tiny_model.npz"),
                                     ("pose noise", tmp / "noisy", model)):
        if what == "pose noise":
            run(binary, "generate", "--out", source, "--identities", "3", "--poses", "4", "--triplets", "2",
                "--pose-noise", "0.01", "--quiet")
        try:
            export([(source, "train")], model_path, tmp / "refused")
            check(False, f"export refuses a dataset with {what}")
        except ValueError as e:
            check(True, f"export refuses a dataset with {what}: {e}")
    return plan


def test_whole_batch(split):
    """Whole-mesh batches: identity and target as stored; the pose mesh in the model's order when
    aligned, else the same vertices in another order."""
    rows = [0, 3, 5]
    aligned = split.whole_batch(rows, torch.Generator().manual_seed(0), aligned=1.0)
    shuffled = split.whole_batch(rows, torch.Generator().manual_seed(0), aligned=0.0)
    check(torch.equal(aligned["identity"], split.identity[rows]) and torch.equal(aligned["target"], split.target[rows])
          and torch.equal(aligned["pose"], split.pose[rows]) and aligned["faces"].shape == (3, *split.faces.shape),
          "an aligned whole-mesh batch holds the meshes in the model's order, with the model's faces")
    same_points = all(torch.equal(torch.unique(shuffled["pose"][b], dim=0), torch.unique(split.pose[r], dim=0))
                      for b, r in enumerate(rows))
    check(same_points and not torch.equal(shuffled["pose"], split.pose[rows]),
          "an unaligned whole-mesh batch holds the pose mesh's vertices in another order")


def test_parts(tmp):
    folder = tmp / "parts"
    folder.mkdir()
    long = {"x": torch.arange(3000, dtype=torch.float32)}
    train_gpu.save_in_parts(long, folder, "s.pt", part_bytes=5000)
    count = len(list(folder.glob("s.pt.part*")))
    back = torch.load(io.BytesIO(train_gpu.read_parts(folder, "s.pt")))
    check(count == 3 and torch.equal(back["x"], long["x"]),
          f"a 12 KB state in 3 parts of 5000 bytes joins back ({count})")
    train_gpu.save_in_parts({"x": torch.zeros(10)}, folder, "s.pt", part_bytes=5000)
    check(sorted(p.name for p in folder.iterdir()) == ["s.pt.part0"], "a shorter save removes the stale parts")


def test_full_width_travels():
    _, training = train_gpu.parser()
    widths = training.get_default("widths")
    model = NPT(widths)
    count = parameter_count(model)
    check(count == 6_054_941, f"train_gpu.py's default widths {widths}: {count:,} parameters")
    optimizer = torch.optim.Adam(model.parameters())
    points = torch.rand(1, 3, 30)
    model(points, points).square().mean().backward()
    optimizer.step()
    state = {"model": model.state_dict(), "optimizer": optimizer.state_dict()}
    buffer = io.BytesIO()
    torch.save(train_gpu.travel_state(state), buffer)
    size = len(buffer.getvalue())
    check(size <= 4 * train_gpu.PART_BYTES, f"a full-width state with Adam moments comes back in 4 parts of "
                                            f"15 MiB: {size / 2 ** 20:.1f} MiB")


def train_tiny(plan, out, *extra):
    return run(sys.executable, TRAIN_GPU, "train", "--plan", plan, "--out", out, "--eval-splits", "train",
               "--widths", "4,8,16", "--batch", "2", "--points", "300", "--warmup", "2", "--threads", "1",
               "--device", "cpu", "--print-every", "0", *extra)


def last_row(path):
    with open(path) as f:
        return list(csv.DictReader(f))[-1]


def output_difference(a, b, split):
    """The largest difference (m) between the predictions of weights a and b on the split's meshes.
    Not the weights': a bias before an instance norm changes nothing, and its gradient is rounding
    noise, so it moves by about lr a step whatever its start."""
    predictions = []
    for weights in (a, b):
        network = NPT((4, 8, 16))
        network.load_state_dict(weights)
        with torch.no_grad():
            predictions.append(network(split.pose.transpose(1, 2), split.identity.transpose(1, 2)))
    return (predictions[0] - predictions[1]).abs().max().item()


def test_tiny_training(binary, data, plan, tmp):
    out = tmp / "tiny"
    train_tiny(plan, out, "--max-steps", "4")
    check((out / "state.pt.part0").exists() and not (out / "model.pt").exists(),
          "train_gpu.py writes its state in parts, and no more")
    run(sys.executable, TRAIN_GPU, "unpack", out)
    weights = torch.load(out / "model.pt")
    network = NPT((4, 8, 16))
    network.load_state_dict(weights)  # strict: every key and shape of the original module
    check(True, "npt_model.NPT loads the unpacked weights")
    report = json.loads(run(binary, "check", "--weights", out / "model.pt", "--data", data, "--split", "train",
                            "--json", "--threads", "1"))
    checked = 1e4 * report["splits"]["train"]["network"]["mean"]
    own = float(last_row(out / "eval.csv")["pmd_train_x1e4"])
    check(report["network"]["widths"].startswith("encoder 3→4→8→16") and abs(checked - own) <= 1e-3 * own,
          f"smplsynth check scores the weights {checked:.3f} as train_gpu.py did ({own:.3f})")

    constant = ("--schedule", "constant")
    train_tiny(plan, tmp / "whole", "--max-steps", "6", *constant)
    train_tiny(plan, tmp / "split", "--max-steps", "3", *constant)
    run(sys.executable, TRAIN_GPU, "unpack", tmp / "split")
    halfway = torch.load(tmp / "split" / "model.pt")
    resumed = train_tiny(plan, tmp / "split", "--max-steps", "6", "--resume", *constant)
    for name in ("whole", "split"):
        run(sys.executable, TRAIN_GPU, "unpack", tmp / name)
    whole, split = torch.load(tmp / "whole" / "model.pt"), torch.load(tmp / "split" / "model.pt")
    meshes = SplitInMemory.read(data, "train")
    moved, apart = output_difference(halfway, whole, meshes), output_difference(split, whole, meshes)
    check("resumed" in resumed and apart <= 1e-2 * moved,
          f"--resume continues: predictions {apart:.1e} m from the uninterrupted run's (3 steps move them "
          f"{moved:.1e} m)")

    # The CPU trainer continues the device's state on the dataset the plan came from.
    cpu = tmp / "cpu"
    cpu.mkdir()
    (cpu / "state.pt").write_bytes((tmp / "split" / "state.pt").read_bytes())
    continued = run(sys.executable, NPT_TOOLS / "train.py", data, "--out", cpu, "--widths", "4,8,16", "--batch", "2",
                    "--points", "300", "--aligned", "0.5", "--lr", "1e-3", "--warmup", "2", "--threads", "1",
                    "--print-every", "0", "--epochs", "1000", "--max-steps", "8", "--resume", *constant)
    train_tiny(plan, tmp / "eight", "--max-steps", "8", *constant)
    run(sys.executable, TRAIN_GPU, "unpack", tmp / "eight")
    apart = output_difference(torch.load(cpu / "model.pt"), torch.load(tmp / "eight" / "model.pt"), meshes)
    check("resumed" in continued and apart <= 1e-2 * moved,
          f"train.py --resume continues the unpacked state on the CPU: predictions {apart:.1e} m from "
          "train_gpu.py's 8 steps")


def test_budget(plan, tmp):
    out = tmp / "budget"
    start = time.monotonic()
    printed = train_tiny(plan, out, "--minutes", "0.5", "--points", "0")
    seconds = time.monotonic() - start
    state = train_gpu.read_travel_state(out)
    planned = state["settings"]["max_steps"]
    # What is promised is the budget (the interpreter's own start-up, before the script's clock,
    # gets a few seconds). On a loaded machine the probe's rate can be optimistic, and the hard stop
    # then ends the run before the planned last step: that is the guard working, not a failure. A
    # machine loaded tenfold (training beside the tests) plans a single step.
    check("probe:" in printed and planned >= 1 and 1 <= state["steps"] <= planned and seconds <= 35,
          f"--minutes 0.5 fits the schedule to the budget: {state['steps']} of {planned} planned steps "
          f"in {seconds:.0f} s")
    check(int(last_row(out / "eval.csv")["step"]) == state["steps"], "the last evaluation is at the last step")


def main():
    binary = Path(sys.argv[1])
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        model = tmp / "default_body.npz"
        run(binary, "model", "synth", "--out", model, "--quiet")
        test_lbs(binary, REPO / "tests" / "data" / "tiny_model.npz", REPO / "tests" / "data" / "tiny_forward_ref.npz",
                 tmp, "the tiny model")
        random_params(tmp / "params.npz", 8)
        test_lbs(binary, model, tmp / "params.npz", tmp, "the default body")
        data = tmp / "data"
        run(binary, "generate", "--out", data, "--identities", "3", "--poses", "4", "--triplets", "6", "--quiet")
        plan = test_export(binary, data, model, tmp)
        test_parts(tmp)
        test_full_width_travels()
        test_tiny_training(binary, data, plan, tmp)
        test_budget(plan, tmp)
    finish()


if __name__ == "__main__":
    main()
