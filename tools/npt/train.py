#!/usr/bin/python3
"""Train the NPT pose-transfer network on a dataset made by `smplsynth generate` (h5 layout).

The recipe of the authors' released code (docs/design.md section 5):

  * Adam, learning rate 5e-5, batch 8;
  * loss = mean((pred - gt)^2) + 0.0005 * edge, where edge is the mean over faces of
    sum over the face's 3 edges of |len_pred / len_identity - 1| (lengths in the identity mesh);
  * vertex order shuffled on the fly as in the NPT loader (identity and ground truth share one
    permutation, the pose mesh gets another), every mesh centred on its bounding box;
  * Conv1d weights initialised from N(0, 0.02), biases left at PyTorch's default.

Either variant (`--variant original|maxpool`) and any width (`--widths C1,C2,C3`, the encoder's
three widths; the decoder follows as C3+3, (C3+3)//2, (C3+3)//4; the paper's net is 64,128,1024).

How a step is computed (docs/weights.md measures each choice):

  --points N       train on N-point subsets of each mesh (subsets.py: the corners of N/3 random
                   faces of the identity, with the edge loss on those faces; N random pose
                   vertices, or --pose-points), the split held in memory. Evaluation is always
                   on whole meshes.
                   0: whole meshes, each pose mesh in a vertex order of its own, as the NPT loader
                   shuffles them: the baseline of tools/bench/train_vs_baseline.sh.
  --aligned F      the fraction of items whose pose points are the identity's vertices in the
                   identity's order, as `smplsynth check` presents test pairs stored in the
                   model's order (subsets.py says why both pairings are needed).
  --schedule       constant, or cosine decay to 0 at --max-steps after --warmup linear steps.

Output folder OUT:
  OUT/model.pt        torch.save(model.state_dict()), after every epoch and every --save-every
                      steps: what `smplsynth check --weights` and `smplsynth transfer` read
  OUT/state.pt        model + optimizer + position + settings, for --resume
  OUT/log.csv         one line per finished epoch: epoch, steps, loss, mse, edge, seconds
  OUT/eval.csv        with --eval-every: step, seconds of training, PMD x 1e4 of each evaluated
                      split at full resolution (both meshes centred on their bounding boxes)
  OUT/model-epochN.pt the weights after epoch N (with --keep-epochs)

Resumable: `--resume` continues from OUT/state.pt at the exact batch it stopped after. Batches
are drawn from a permutation seeded by (--seed, epoch) and subsets from a generator seeded by
(--seed, step), so an interrupted and resumed run sees the same batches as an uninterrupted one.
`--minutes M` stops cleanly (saving) after M minutes.

Runs on the CPU (Debian's python3-torch) or on a GPU when one is there (`--device auto`);
train_gpu.py runs this trainer on meshes it rebuilds on a GPU from a plan's parameters.

  /usr/bin/python3 tools/npt/train.py DATA_DIR --out OUT [--epochs 10] [--widths 64,128,1024]
"""

import argparse
import csv
import math
import os
import sys
import time
from pathlib import Path

# torch's own threads (--threads) split each operation; OpenBLAS's threads beside them would
# oversubscribe the cores (measured slower on 2 cores: docs/weights.md).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def keep_freed_memory():
    """Make glibc keep the memory of freed tensors for the next step instead of returning it.

    PyTorch allocates every CPU tensor with malloc. By default glibc hands large freed blocks back
    to the kernel (mmap threshold, heap trimming), so each step faults its activations in anew:
    about 1,600 page faults a step at 255 points, a third of the step on a virtual machine, where
    a fault costs 10-25 us (docs/performance.md). Blocks up to 32 MiB (the ceiling of glibc's own
    dynamic threshold) now come from the heap, and the heap is not trimmed; memory stays at the
    peak of a step. This holds for the whole process from the import of this module on (so also
    for train_gpu.py). Without glibc (no mallopt) nothing changes."""
    import ctypes
    mallopt = getattr(ctypes.CDLL(None), "mallopt", None)
    if mallopt is not None:
        M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # glibc's malloc.h
        mallopt(M_MMAP_THRESHOLD, 32 << 20)
        mallopt(M_TRIM_THRESHOLD, 1 << 30)


keep_freed_memory()
import torch  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from npt_model import NPT, parameter_count  # noqa: E402
from subsets import SplitInMemory, centred  # noqa: E402

STATE_FORMAT = "smplsynth-npt-train-state-2"


def init_weights(module):
    """NPT's weights_init: every convolution's weight from N(0, 0.02)."""
    if isinstance(module, torch.nn.Conv1d):
        module.weight.data.normal_(0.0, 0.02)


def edge_lengths(vertices, faces):
    """vertices (B, V, 3), faces (B, F, 3) int64 -> (B, F, 3): lengths of edges 01, 12, 20."""
    batch = torch.arange(vertices.shape[0], device=vertices.device)[:, None, None]
    corners = vertices[batch, faces]                     # (B, F, 3 corners, 3 xyz)
    return (corners - corners.roll(-1, dims=2)).norm(dim=3)


def edge_loss(pred, identity, faces):
    """Mean over faces (and the batch) of sum over edges |len_pred / len_identity - 1|."""
    ratio = edge_lengths(pred, faces) / edge_lengths(identity, faces)
    return (ratio - 1).abs().sum(dim=2).mean()


def npt_loss(pred, target, identity, faces, edge_weight):
    """-> (loss, mse, edge); pred/target/identity (B, V, 3) in the identity's vertex order."""
    mse = torch.mean((pred - target) ** 2)
    edge = edge_loss(pred, identity, faces)
    return mse + edge_weight * edge, mse, edge


def pmd(pred, target):
    """PMD of each item, m²: mean over vertices and coordinates of the squared difference, both
    meshes centred on their own bounding boxes (what `smplsynth check` reports). (B, V, 3) -> (B,)"""
    return ((centred(pred) - centred(target)) ** 2).mean(dim=(1, 2))


def parse_widths(text):
    try:
        widths = tuple(int(w) for w in text.split(","))
    except ValueError:
        widths = ()
    if len(widths) != 3 or min(widths) < 1:
        raise argparse.ArgumentTypeError(f"--widths {text!r}: expected three positive integers C1,C2,C3")
    return widths


def save_atomically(obj, path):
    """torch.save to PATH.partial, then rename: an interrupted save never leaves a torn file."""
    partial = path.with_name(path.name + ".partial")
    torch.save(obj, partial)
    os.replace(partial, path)


def epoch_batches(length, batch, seed, epoch):
    """The epoch's batches of sample indices, from a permutation seeded by (seed, epoch)."""
    generator = torch.Generator().manual_seed(seed * 1_000_003 + epoch)
    order = torch.randperm(length, generator=generator).tolist()
    return [order[k:k + batch] for k in range(0, length - batch + 1, batch)]  # full batches only


def learning_rate(args, step):
    """The rate of step `step` (0-based): --lr, after --warmup linear steps, decayed by --schedule."""
    scale = min(1.0, (step + 1) / args.warmup) if args.warmup else 1.0
    if args.schedule == "cosine":
        scale *= 0.5 * (1 + math.cos(math.pi * min(step, args.max_steps) / args.max_steps))
    return args.lr * scale


def chosen_device(name):
    """--device: auto is a GPU when there is one."""
    return torch.device(("cuda" if torch.cuda.is_available() else "cpu") if name == "auto" else name)


def read_datasets(args):
    """-> (the training split, {name: SplitInMemory} of the evaluated splits) from dataset.h5
    files, held in memory."""
    dataset = SplitInMemory.read(args.data, args.split)
    evaluated = {split: SplitInMemory.read(args.eval_data or args.data, split)
                 for split in args.eval_splits} if args.eval_every else {}
    return dataset, evaluated


class Trainer:
    """The training loop over a split, a SplitInMemory (batches of subsets or whole meshes,
    gathered on the device the meshes are on); `evaluated` holds the SplitInMemory splits that
    --eval-every scores."""

    def __init__(self, args, dataset, evaluated):
        self.args = args
        self.device = chosen_device(args.device)
        self.out = Path(args.out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.dataset, self.evaluated = dataset, evaluated
        if args.points and max(args.points, args.pose_points) > dataset.pose.shape[1]:
            raise ValueError(f"--points {args.points} / --pose-points {args.pose_points}: the meshes of "
                             f"{dataset.path} have only {dataset.pose.shape[1]} vertices")
        if len(dataset) < args.batch:
            raise ValueError(f"{dataset.path}: split {args.split!r} has {len(dataset)} "
                             f"triplets, fewer than one batch of {args.batch}")
        torch.manual_seed(args.seed)
        self.model = NPT(args.widths, maxpool=args.variant == "maxpool").to(self.device)
        self.model.apply(init_weights)
        if args.init:
            self.model.load_state_dict(torch.load(args.init, map_location=self.device))
        # foreach: one call per operation over all the parameters, not a Python loop over them (the
        # default on a GPU only in PyTorch 1.13; on the CPU, a third of Adam's time at these widths).
        self.optimizer = torch.optim.Adam(self.model.parameters(), lr=args.lr, foreach=True)
        self.epoch, self.batch_in_epoch, self.steps, self.seconds = 0, 0, 0, 0.0
        if args.resume:
            self.load_state()

    def settings(self):
        args = self.args
        return {"variant": args.variant, "widths": list(args.widths), "batch": args.batch, "lr": args.lr,
                "edge_weight": args.edge_weight, "seed": args.seed, "split": args.split,
                "points": args.points, "pose_points": args.pose_points, "aligned": args.aligned,
                "init": args.init, "schedule": args.schedule,
                "warmup": args.warmup, "max_steps": args.max_steps if args.schedule == "cosine" else 0}

    def read_saved_state(self):
        """-> (the state dict save() wrote, where it came from)."""
        path = self.out / "state.pt"
        if not path.exists():
            raise ValueError(f"{path}: --resume needs the state of an earlier run; there is none")
        return torch.load(path, map_location=self.device), path

    def write_saved_state(self, state):
        save_atomically(state, self.out / "state.pt")
        save_atomically(state["model"], self.out / "model.pt")

    def load_state(self):
        state, path = self.read_saved_state()
        if state.get("format") != STATE_FORMAT:
            raise ValueError(f"{path}: not a train.py state of this version (format {state.get('format')!r})")
        # Settings added since a state was written take their defaults.
        state["settings"] = {"aligned": 0.0, "init": None, **state["settings"]}
        if state["settings"] != self.settings():
            raise ValueError(f"{path}: was trained with {state['settings']}, "
                             f"but this run asks for {self.settings()}")
        self.model.load_state_dict(state["model"])
        self.optimizer.load_state_dict(state["optimizer"])
        self.epoch, self.batch_in_epoch, self.steps = state["epoch"], state["batch_in_epoch"], state["steps"]
        self.seconds = state["seconds"]
        torch.set_rng_state(state["torch_rng"])
        print(f"resumed {path}: epoch {self.epoch}, batch {self.batch_in_epoch}, step {self.steps}")

    def save(self):
        weights = {k: v.detach().cpu() for k, v in self.model.state_dict().items()}
        self.write_saved_state({"format": STATE_FORMAT, "settings": self.settings(), "model": weights,
                                "optimizer": self.optimizer.state_dict(), "epoch": self.epoch,
                                "batch_in_epoch": self.batch_in_epoch, "steps": self.steps,
                                "seconds": self.seconds, "torch_rng": torch.get_rng_state()})

    def log_epoch(self, totals, count, seconds):
        path = self.out / "log.csv"
        new = not path.exists()
        with open(path, "a", newline="") as f:
            writer = csv.writer(f)
            if new:
                writer.writerow(["epoch", "steps", "loss", "mse", "edge", "seconds"])
            row = [self.epoch, self.steps] + [f"{t / max(count, 1):.6e}" for t in totals] + [f"{seconds:.1f}"]
            writer.writerow(row)
        print(f"epoch {self.epoch}: {count} batches, loss {row[2]}, mse {row[3]}, edge {row[4]}, "
              f"{seconds:.0f} s", flush=True)

    def predict(self, pose, identity):
        """pose (B, Vp, 3), identity (B, Vi, 3), centred -> (B, Vi, 3)."""
        return self.model(pose.transpose(1, 2), identity.transpose(1, 2))

    def evaluate(self):
        """Mean PMD (m²) of each --eval-splits split, on whole meshes."""
        means = {}
        with torch.no_grad():
            for split, data in self.evaluated.items():
                total = 0.0
                for start in range(0, len(data), 8):
                    rows = slice(start, start + 8)
                    pred = self.predict(data.pose[rows].to(self.device), data.identity[rows].to(self.device))
                    total += pmd(pred, data.target[rows].to(self.device)).sum().item()
                means[split] = total / len(data)
        return means

    def log_evaluation(self):
        path = self.out / "eval.csv"
        means = self.evaluate()
        new = not path.exists()
        with open(path, "a", newline="") as f:
            writer = csv.writer(f)
            if new:
                writer.writerow(["step", "seconds"] + [f"pmd_{split}_x1e4" for split in means])
            writer.writerow([self.steps, f"{self.seconds:.1f}"] + [f"{1e4 * m:.3f}" for m in means.values()])
        print(f"  step {self.steps}: PMD x 1e4 " +
              ", ".join(f"{split} {1e4 * m:.2f}" for split, m in means.items()), flush=True)

    def batches(self, indices_per_batch):
        """The batches of one epoch from the batch at self.batch_in_epoch on, as dicts of identity,
        pose, target (B, V, 3) and faces (B, F, 3), on the device of the dataset's meshes."""
        first_step = self.steps
        for offset, indices in enumerate(indices_per_batch[self.batch_in_epoch:]):
            step = first_step + offset
            generator = torch.Generator().manual_seed(self.args.seed * 1_000_003 + step)
            if self.args.points:
                yield self.dataset.subset_batch(indices, self.args.points // 3, generator,
                                                self.args.pose_points, self.args.aligned)
            else:
                yield self.dataset.whole_batch(indices, generator, self.args.aligned)

    def step(self, batch):
        for group in self.optimizer.param_groups:
            group["lr"] = learning_rate(self.args, self.steps)
        identity, pose, target, faces = (batch[k].to(self.device) for k in ("identity", "pose", "target", "faces"))
        pred = self.predict(pose, identity)
        loss, mse, edge = npt_loss(pred, target, identity, faces, self.args.edge_weight)
        self.optimizer.zero_grad()
        loss.backward()
        self.optimizer.step()
        # Tensors, not numbers: reading one would wait for a GPU to finish the step.
        return loss.detach(), mse.detach(), edge.detach()

    def run(self):
        args = self.args
        deadline = time.monotonic() + args.minutes * 60 if args.minutes else None
        print(f"NPT {args.variant} {args.widths}: {parameter_count(self.model)} parameters, "
              f"{len(self.dataset)} triplets in {args.split!r}, device {self.device}, "
              f"{f'{args.points}-point subsets' if args.points else 'whole meshes'}"
              f"{f' ({args.pose_points} of the pose mesh)' if args.pose_points else ''}", flush=True)
        self.rate = [0, 0.0]  # steps and seconds of this run, after its first (warm-up) step
        first_epoch = self.epoch
        while self.epoch < args.epochs:
            indices_per_batch = epoch_batches(len(self.dataset), args.batch, args.seed, self.epoch)
            totals, count, start = [0.0, 0.0, 0.0], 0, time.monotonic()
            clock = time.monotonic()
            for batch in self.batches(indices_per_batch):
                totals = [t + v for t, v in zip(totals, self.step(batch))]
                count += 1
                self.batch_in_epoch += 1
                self.steps += 1
                now = time.monotonic()
                if count > 1 or self.epoch != first_epoch:
                    self.rate = [self.rate[0] + 1, self.rate[1] + now - clock]
                self.seconds, clock = self.seconds + now - clock, now
                if args.print_every and count % args.print_every == 0:
                    print(f"  epoch {self.epoch} batch {self.batch_in_epoch}/{len(indices_per_batch)}: mean loss "
                          f"{totals[0] / count:.4e} ({(now - start) / count:.3f} s/step)", flush=True)
                if args.eval_every and self.steps % args.eval_every == 0:
                    self.log_evaluation()
                    clock = time.monotonic()  # evaluation is not training time
                if args.save_every and self.steps % args.save_every == 0:
                    self.save()
                if args.max_steps and self.steps >= args.max_steps or deadline and time.monotonic() > deadline:
                    self.save()
                    print(f"stopped at step {self.steps} (epoch {self.epoch}, batch {self.batch_in_epoch}); "
                          f"continue with --resume", flush=True)
                    self.print_rate()
                    return
            self.log_epoch(totals, count, time.monotonic() - start)
            self.epoch, self.batch_in_epoch = self.epoch + 1, 0
            self.save()
            if args.keep_epochs:
                save_atomically(torch.load(self.out / "model.pt"), self.out / f"model-epoch{self.epoch}.pt")
        print(f"done: {self.epoch} epochs, {self.steps} steps; weights in {self.out / 'model.pt'}")
        self.print_rate()

    def print_rate(self):
        """The training rate of this run, for tools/bench/train_vs_baseline.sh."""
        steps, seconds = self.rate
        if steps:
            print(f"rate: {steps * self.args.batch / seconds:.2f} triplets/s "
                  f"({seconds / steps:.4f} s/step over {steps} steps after the first)", flush=True)


def add_recipe_arguments(ap):
    """The options of a training run that train.py and train_gpu.py share."""
    ap.add_argument("--out", required=True, help="folder for the weights, the state and the logs")
    ap.add_argument("--split", default="train")
    ap.add_argument("--variant", choices=["original", "maxpool"], default="original")
    ap.add_argument("--widths", type=parse_widths, default=(64, 128, 1024),
                    help="encoder widths C1,C2,C3 (default 64,128,1024: the paper's network)")
    ap.add_argument("--epochs", type=int, default=10)
    ap.add_argument("--max-steps", type=int, default=0, help="stop after this many steps in all (0: no limit)")
    ap.add_argument("--minutes", type=float, default=0, help="stop after this many minutes (0: no limit)")
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--lr", type=float, default=5e-5)
    ap.add_argument("--schedule", choices=["constant", "cosine"], default="constant",
                    help="cosine: decay to 0 at --max-steps")
    ap.add_argument("--warmup", type=int, default=0, help="steps of linear warm-up of the learning rate")
    ap.add_argument("--edge-weight", type=float, default=0.0005)
    # 255 by measurement (docs/performance.md): on a CPU, full-resolution PMD per hour of training
    # at least that of 510 points, at 2.2x the trained triplets a second.
    ap.add_argument("--points", type=int, default=255,
                    help="points per training mesh (a multiple of 3; 0: whole meshes)")
    ap.add_argument("--pose-points", type=int, default=0,
                    help="maxpool: points of each training pose mesh (0: as many as --points)")
    ap.add_argument("--aligned", type=float, default=0.0,
                    help="fraction of items whose pose points are the identity's, in its order")
    ap.add_argument("--init", help="start from these weights (a model.pt) instead of N(0, 0.02)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--save-every", type=int, default=200, help="steps between saves (0: per epoch only)")
    ap.add_argument("--print-every", type=int, default=50, help="steps between progress lines (0: none)")
    ap.add_argument("--eval-every", type=int, default=0,
                    help="steps between evaluations at full resolution (0: none)")
    ap.add_argument("--eval-splits", default="test-seen,test-unseen", type=lambda s: s.split(","),
                    help="splits evaluated by --eval-every (comma-separated)")
    ap.add_argument("--resume", action="store_true", help="continue from the state saved in OUT")
    ap.add_argument("--device", default="auto", help="auto (a GPU when there is one), cpu, cuda, ...")
    ap.add_argument("--threads", type=int, default=0, help="CPU threads for torch (0: torch's default)")


def check_recipe_arguments(ap, args):
    if args.points % 3:
        ap.error(f"--points {args.points}: expected a multiple of 3 (the corners of whole faces)")
    if args.pose_points and args.variant == "original":
        ap.error("--pose-points: the original variant pairs pose point k with identity point k, so both "
                 "meshes need the same count; it is for --variant maxpool")
    if not 0 <= args.aligned <= 1:
        ap.error(f"--aligned {args.aligned}: expected a fraction in [0, 1]")
    if args.threads:
        torch.set_num_threads(args.threads)


def main():
    ap = argparse.ArgumentParser(description="Train NPT on a smplsynth dataset (see the module docstring).")
    ap.add_argument("data", help="folder made by `smplsynth generate` (holds dataset.h5)")
    add_recipe_arguments(ap)
    ap.add_argument("--eval-data", help="dataset the --eval-splits come from (default: DATA)")
    ap.add_argument("--keep-epochs", action="store_true", help="also keep OUT/model-epochN.pt")
    args = ap.parse_args()
    check_recipe_arguments(ap, args)
    if args.schedule == "cosine" and not args.max_steps:
        ap.error("--schedule cosine decays to 0 at --max-steps: give --max-steps")
    try:
        Trainer(args, *read_datasets(args)).run()
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"{ap.prog}: error: {e}")


if __name__ == "__main__":
    main()
