#!/usr/bin/python3
"""Train the NPT pose-transfer network on a dataset made by `smplsynth generate` (h5 layout).

The recipe of the authors' released code (DESIGN.md section 5):

  * Adam, learning rate 5e-5, batch 8;
  * loss = mean((pred - gt)^2) + 0.0005 * edge, where edge is the mean over faces of
    sum over the face's 3 edges of |len_pred / len_identity - 1| (lengths in the identity mesh);
  * vertex order shuffled on the fly as in the NPT loader (identity and ground truth share one
    permutation, the pose mesh gets another), every mesh centred on its bounding box;
  * Conv1d weights initialised from N(0, 0.02), biases left at PyTorch's default.

Either variant (`--variant original|maxpool`) and any width (`--widths C1,C2,C3`, the encoder's
three widths; the decoder follows as C3+3, (C3+3)//2, (C3+3)//4; the paper's net is 64,128,1024).

Output folder OUT:
  OUT/model.pt        torch.save(model.state_dict()), after every epoch and every --save-every
                      steps: what `smplsynth check --weights` and `smplsynth transfer` read
  OUT/state.pt        model + optimizer + position + settings, for --resume
  OUT/log.csv         one line per finished epoch: epoch, steps, loss, mse, edge, seconds
  OUT/model-epochN.pt the weights after epoch N (with --keep-epochs)

Resumable: `--resume` continues from OUT/state.pt at the exact batch it stopped after. Batches
are drawn from a permutation seeded by (--seed, epoch), so an interrupted and resumed run sees
the same batches as an uninterrupted one. `--minutes M` stops cleanly (saving) after M minutes.

Runs on the CPU (Debian's python3-torch) or on a GPU when one is there (`--device auto`).

  /usr/bin/python3 tools/npt/train.py DATA_DIR --out OUT [--epochs 10] [--widths 64,128,1024]
"""

import argparse
import csv
import os
import sys
import time
from pathlib import Path

import torch
from torch.utils.data import DataLoader

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent.parent / "examples"))
from npt_model import NPT, parameter_count  # noqa: E402
from torch_dataset import SmplsynthTriplets  # noqa: E402

STATE_FORMAT = "smplsynth-npt-train-state-1"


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


class Trainer:
    def __init__(self, args):
        self.args = args
        self.device = torch.device(
            ("cuda" if torch.cuda.is_available() else "cpu") if args.device == "auto" else args.device)
        self.out = Path(args.out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.dataset = SmplsynthTriplets(args.data, args.split, shuffle_points=True)
        if len(self.dataset) < args.batch:
            raise ValueError(f"{self.dataset.path}: split {args.split!r} has {len(self.dataset)} "
                             f"triplets, fewer than one batch of {args.batch}")
        torch.manual_seed(args.seed)
        self.model = NPT(args.widths, maxpool=args.variant == "maxpool").to(self.device)
        self.model.apply(init_weights)
        self.optimizer = torch.optim.Adam(self.model.parameters(), lr=args.lr)
        self.epoch, self.batch_in_epoch, self.steps = 0, 0, 0
        if args.resume:
            self.load_state()

    def settings(self):
        return {"variant": self.args.variant, "widths": list(self.args.widths),
                "batch": self.args.batch, "lr": self.args.lr, "edge_weight": self.args.edge_weight,
                "seed": self.args.seed, "split": self.args.split}

    def load_state(self):
        path = self.out / "state.pt"
        if not path.exists():
            raise ValueError(f"{path}: --resume needs the state of an earlier run; there is none")
        state = torch.load(path, map_location=self.device)
        if state.get("format") != STATE_FORMAT:
            raise ValueError(f"{path}: not a train.py state (format {state.get('format')!r})")
        if state["settings"] != self.settings():
            raise ValueError(f"{path}: was trained with {state['settings']}, "
                             f"but this run asks for {self.settings()}")
        self.model.load_state_dict(state["model"])
        self.optimizer.load_state_dict(state["optimizer"])
        self.epoch, self.batch_in_epoch, self.steps = state["epoch"], state["batch_in_epoch"], state["steps"]
        torch.set_rng_state(state["torch_rng"])
        print(f"resumed {path}: epoch {self.epoch}, batch {self.batch_in_epoch}, step {self.steps}")

    def save(self):
        weights = {k: v.detach().cpu() for k, v in self.model.state_dict().items()}
        save_atomically({"format": STATE_FORMAT, "settings": self.settings(), "model": weights,
                         "optimizer": self.optimizer.state_dict(), "epoch": self.epoch,
                         "batch_in_epoch": self.batch_in_epoch, "steps": self.steps,
                         "torch_rng": torch.get_rng_state()}, self.out / "state.pt")
        save_atomically(weights, self.out / "model.pt")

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

    def step(self, batch):
        identity = batch["identity_vertices"].to(self.device)   # (B, V, 3)
        pose = batch["pose_vertices"].to(self.device)
        target = batch["target_vertices"].to(self.device)
        faces = batch["faces"].to(self.device)                   # (B, F, 3), identity order
        pred = self.model(pose.transpose(1, 2), identity.transpose(1, 2))
        loss, mse, edge = npt_loss(pred, target, identity, faces, self.args.edge_weight)
        self.optimizer.zero_grad()
        loss.backward()
        self.optimizer.step()
        return loss.item(), mse.item(), edge.item()

    def run(self):
        args = self.args
        deadline = time.monotonic() + args.minutes * 60 if args.minutes else None
        print(f"NPT {args.variant} {args.widths}: {parameter_count(self.model)} parameters, "
              f"{len(self.dataset)} triplets in {args.split!r}, device {self.device}", flush=True)
        while self.epoch < args.epochs:
            batches = epoch_batches(len(self.dataset), args.batch, args.seed, self.epoch)
            # A private generator: DataLoader draws a worker base seed from it per epoch, which
            # would otherwise move the global RNG (the vertex shuffles) differently on --resume.
            loader = DataLoader(self.dataset, batch_sampler=batches[self.batch_in_epoch:],
                                num_workers=args.workers,
                                generator=torch.Generator().manual_seed(args.seed + self.epoch))
            totals, count, start = [0.0, 0.0, 0.0], 0, time.monotonic()
            for batch in loader:
                totals = [t + v for t, v in zip(totals, self.step(batch))]
                count += 1
                self.batch_in_epoch += 1
                self.steps += 1
                if args.print_every and count % args.print_every == 0:
                    print(f"  epoch {self.epoch} batch {self.batch_in_epoch}/{len(batches)}: mean loss "
                          f"{totals[0] / count:.4e} ({(time.monotonic() - start) / count:.2f} s/step)", flush=True)
                if args.save_every and self.steps % args.save_every == 0:
                    self.save()
                if args.max_steps and self.steps >= args.max_steps or deadline and time.monotonic() > deadline:
                    self.save()
                    print(f"stopped at step {self.steps} (epoch {self.epoch}, batch {self.batch_in_epoch}); "
                          f"continue with --resume", flush=True)
                    return
            self.log_epoch(totals, count, time.monotonic() - start)
            self.epoch, self.batch_in_epoch = self.epoch + 1, 0
            self.save()
            if args.keep_epochs:
                save_atomically(torch.load(self.out / "model.pt"), self.out / f"model-epoch{self.epoch}.pt")
        print(f"done: {self.epoch} epochs, {self.steps} steps; weights in {self.out / 'model.pt'}")


def main():
    ap = argparse.ArgumentParser(description="Train NPT on a smplsynth dataset (see the module docstring).")
    ap.add_argument("data", help="folder made by `smplsynth generate` (holds dataset.h5)")
    ap.add_argument("--out", required=True, help="folder for model.pt, state.pt and log.csv")
    ap.add_argument("--split", default="train")
    ap.add_argument("--variant", choices=["original", "maxpool"], default="original")
    ap.add_argument("--widths", type=parse_widths, default=(64, 128, 1024),
                    help="encoder widths C1,C2,C3 (default 64,128,1024: the paper's network)")
    ap.add_argument("--epochs", type=int, default=10)
    ap.add_argument("--max-steps", type=int, default=0, help="stop after this many steps in all (0: no limit)")
    ap.add_argument("--minutes", type=float, default=0, help="stop after this many minutes (0: no limit)")
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--lr", type=float, default=5e-5)
    ap.add_argument("--edge-weight", type=float, default=0.0005)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--save-every", type=int, default=200, help="steps between saves (0: per epoch only)")
    ap.add_argument("--print-every", type=int, default=50, help="steps between progress lines (0: none)")
    ap.add_argument("--keep-epochs", action="store_true", help="also keep OUT/model-epochN.pt")
    ap.add_argument("--resume", action="store_true", help="continue from OUT/state.pt")
    ap.add_argument("--device", default="auto", help="auto (a GPU when there is one), cpu, cuda, ...")
    ap.add_argument("--threads", type=int, default=0, help="CPU threads for torch (0: torch's default)")
    ap.add_argument("--workers", type=int, default=0, help="DataLoader worker processes")
    args = ap.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    try:
        Trainer(args).run()
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"{ap.prog}: error: {e}")


if __name__ == "__main__":
    main()
