#!/usr/bin/python3
"""The GPU path: train NPT on a machine that has PyTorch but none of our C++ build or data.

What travels is a plan folder (gpu_plan.py: the model file and the plan's betas, poses and triplet
tables, about 1 MB); the meshes are rebuilt there by smpl_lbs.py, on the GPU, and train.py's
Trainer trains on them (the same loss, subsets, pairings and schedule as on the CPU).

  export   (here, with h5py) a plan folder from generated datasets:
             train_gpu.py export --data data/ids120 --eval-data data/npt --model MODEL.npz --out gpu-plan
  train    (on the device, or on a CPU in a tiny mode) within a wall-clock budget:
             python3 tools/npt/train_gpu.py train --plan gpu-plan --out $OUT --minutes 8
  unpack   (here) OUT's state parts -> OUT/state.pt and OUT/model.pt (the weights, with the
           original state_dict names, for `smplsynth check --weights`):
             /usr/bin/python3 tools/npt/train_gpu.py unpack OUT

train: `--minutes M` is the budget of the whole command, mesh building, evaluation and saving
included. Unless --max-steps is given, a short probe times a training step and the run's
--max-steps (the end of the cosine schedule) is set to what the budget affords; a hard stop at the
budget saves what there is. Every --save-every steps (default: a twentieth of the run) OUT gets the
resumable state of train.py (model, optimizer, position, settings) in parts of at most 15 MiB,
OUT/state.pt.part0, part1, ..., since files of at most 16 MiB come back from the device; its Adam
moments are rounded to bfloat16 there, so that a full-width state (24 MB of weights, 48 MB of
moments) comes back as 46 MiB in four parts. OUT/log.csv and OUT/eval.csv (PMD x 1e4 of the test
splits at full resolution, every tenth of the run and at the end) are train.py's. `--resume`
continues from the parts in OUT (train.py --resume also continues an unpacked state.pt on the
CPU, on the datasets the plan came from).
"""

import argparse
import copy
import io
import os
import sys
import time
from pathlib import Path

START = time.monotonic()  # --minutes counts from here: imports and CUDA's start-up are in the budget

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import torch  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from gpu_plan import export, read_splits  # noqa: E402
from train import (Trainer, add_recipe_arguments, check_recipe_arguments, chosen_device,  # noqa: E402
                   epoch_batches)

PART_BYTES = 15 * 2 ** 20   # the device returns files of at most 16 MiB
MOMENTS = ("exp_avg", "exp_avg_sq")
PROBE_STEPS = (5, 20)       # untimed warm-up steps (cuDNN's autotuning, the allocator), timed steps
FINAL_SECONDS = 20          # kept back from the budget for the last save and the exit


def save_in_parts(obj, folder, name, part_bytes=PART_BYTES):
    """torch.save(obj) as FOLDER/NAME.part0, part1, ... of at most part_bytes each, each written
    whole then renamed; parts left from a longer earlier save are removed."""
    buffer = io.BytesIO()
    torch.save(obj, buffer)
    data = buffer.getvalue()
    count = max(1, -(-len(data) // part_bytes))
    for k in range(count):
        path = folder / f"{name}.part{k}"
        partial = path.with_name(path.name + ".partial")
        partial.write_bytes(data[k * part_bytes:(k + 1) * part_bytes])
        os.replace(partial, path)
    k = count
    while (folder / f"{name}.part{k}").exists():
        (folder / f"{name}.part{k}").unlink()
        k += 1


def read_parts(folder, name):
    """The bytes of FOLDER/NAME.part0, part1, ... joined."""
    parts = []
    while (folder / f"{name}.part{len(parts)}").exists():
        parts.append((folder / f"{name}.part{len(parts)}").read_bytes())
    if not parts:
        raise ValueError(f"{folder}: no {name}.part0: nothing saved there by train_gpu.py")
    return b"".join(parts)


def travel_state(state):
    """train.py's state with the optimizer's moments as bfloat16 on the CPU (half the bytes; a
    resumed Adam casts them back to float32, the weights themselves stay exact)."""
    optimizer = copy.copy(state["optimizer"])
    optimizer["state"] = {key: {name: value.to("cpu", torch.bfloat16) if name in MOMENTS else value.cpu()
                                for name, value in entry.items()}
                          for key, entry in optimizer["state"].items()}
    return {**state, "optimizer": optimizer}


def read_travel_state(folder, device="cpu"):
    return torch.load(io.BytesIO(read_parts(folder, "state.pt")), map_location=device, weights_only=False)


class TravelTrainer(Trainer):
    """train.py's Trainer, saving its state in the parts that come back from the device."""

    def write_saved_state(self, state):
        save_in_parts(travel_state(state), self.out, "state.pt")

    def read_saved_state(self):
        return read_travel_state(self.out, self.device), self.out / "state.pt.part*"


def probe_seconds(args, dataset, evaluated):
    """-> (seconds of one training step, of one evaluation) of this recipe on this device, timed
    on a throwaway trainer."""
    probe = Trainer(copy.copy(args), dataset, evaluated)
    probe.args.max_steps = 10 ** 9
    start = time.monotonic()
    probe.evaluate()
    evaluation = time.monotonic() - start
    warm, timed = PROBE_STEPS
    batches = probe.batches(epoch_batches(len(dataset), args.batch, args.seed, 0) * (warm + timed))
    synchronize = torch.cuda.synchronize if probe.device.type == "cuda" else (lambda: None)
    for _ in range(warm):
        probe.step(next(batches))
        probe.steps += 1
    synchronize()
    start = time.monotonic()
    for _ in range(timed):
        probe.step(next(batches))
        probe.steps += 1
    synchronize()
    return (time.monotonic() - start) / timed, evaluation


def planned_steps(args, dataset, evaluated):
    """--max-steps from the budget: what is left after an evaluation's worth for each of the
    eleven evaluations and FINAL_SECONDS, at the probed rate, less a tenth for the saves."""
    step, evaluation = probe_seconds(args, dataset, evaluated)
    left = args.minutes * 60 - (time.monotonic() - START) - FINAL_SECONDS - 11 * evaluation
    steps = max(1, int(0.9 * left / step))
    print(f"probe: {step * 1e3:.1f} ms a step, {evaluation:.2f} s an evaluation; {left:.0f} s of training "
          f"left: --max-steps {steps}", flush=True)
    return steps


def train(args):
    device = chosen_device(args.device)
    if device.type == "cuda":
        # TF32 matrix products: ~1e-3 relative error, far below what training moves.
        torch.backends.cuda.matmul.allow_tf32 = torch.backends.cudnn.allow_tf32 = True
        torch.backends.cudnn.benchmark = True
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    splits = read_splits(args.plan, [args.split, *args.eval_splits], device)
    print(f"meshes rebuilt on {device}: " + ", ".join(f"{s} {len(d)} triplets" for s, d in splits.items()) +
          f" ({time.monotonic() - START:.1f} s since start)", flush=True)
    dataset, evaluated = splits[args.split], {s: splits[s] for s in args.eval_splits}
    if args.resume and not args.max_steps:
        args.max_steps = read_travel_state(out)["settings"]["max_steps"]
    planned = not args.max_steps
    if planned:
        args.max_steps = planned_steps(args, dataset, evaluated)
    args.eval_every = args.eval_every or max(1, args.max_steps // 10)
    args.save_every = args.save_every or max(1, args.max_steps // 20)
    if args.minutes:
        args.minutes = (args.minutes * 60 - (time.monotonic() - START) - FINAL_SECONDS) / 60
    trainer = TravelTrainer(args, dataset, evaluated)
    trainer.run()
    if trainer.steps % args.eval_every:
        trainer.log_evaluation()
    print(f"train_gpu: {trainer.steps} steps{' (planned)' if planned else ''} in "
          f"{time.monotonic() - START:.0f} s in all; state parts in {out}", flush=True)


def unpack(folder):
    """FOLDER/state.pt.part* -> FOLDER/state.pt (train.py's state) and FOLDER/model.pt (weights)."""
    folder = Path(folder)
    state = read_travel_state(folder)
    torch.save(state, folder / "state.pt")
    torch.save(state["model"], folder / "model.pt")
    print(f"{folder / 'model.pt'}: step {state['steps']}, {state['settings']}")


def parser():
    ap = argparse.ArgumentParser(description="NPT training on a GPU from a plan (see the module docstring).")
    commands = ap.add_subparsers(dest="command", required=True)
    exporting = commands.add_parser("export", help="a plan folder from generated datasets")
    exporting.add_argument("--data", required=True, help="dataset of the training split")
    exporting.add_argument("--split", default="train")
    exporting.add_argument("--eval-data", help="dataset of the evaluated splits (default: --data)")
    exporting.add_argument("--eval-splits", default="test-seen,test-unseen", type=lambda s: s.split(","))
    exporting.add_argument("--model", required=True, help="the model npz the datasets were made with")
    exporting.add_argument("--out", required=True, help="the plan folder to write")
    training = commands.add_parser("train", help="train within a wall-clock budget")
    training.add_argument("--plan", required=True, help="a folder written by export")
    add_recipe_arguments(training)
    # The recipe of training/runs/ids120-al05-w128 (510 points) at the paper's width; the
    # schedule's end comes from the budget. keep_epochs: a train.py option its Trainer reads, off
    # here (the weights travel in the state).
    training.set_defaults(minutes=8, epochs=10 ** 9, points=510, lr=1e-3, warmup=500, schedule="cosine",
                          aligned=0.5, save_every=0, print_every=1000, keep_epochs=False)
    unpacking = commands.add_parser("unpack", help="OUT's state parts -> OUT/state.pt, OUT/model.pt")
    unpacking.add_argument("folder")
    return ap, training


def main():
    ap, training = parser()
    args = ap.parse_args()
    try:
        if args.command == "export":
            sources = [(args.data, args.split)] + [(args.eval_data or args.data, s) for s in args.eval_splits]
            sizes = export(sources, args.model, args.out)
            print(", ".join(f"{args.out}/{name}: {size:,} bytes" for name, size in sizes.items()))
        elif args.command == "train":
            check_recipe_arguments(training, args)
            if not (args.max_steps or args.minutes):
                training.error("give --minutes (the budget the schedule is fitted to) or --max-steps")
            train(args)
        else:
            unpack(args.folder)
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"{ap.prog}: error: {e}")


if __name__ == "__main__":
    main()
