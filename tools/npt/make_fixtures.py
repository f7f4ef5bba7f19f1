#!/usr/bin/env python3
"""Test fixtures for smplsynth's NPT transfer network and PyTorch checkpoint reader.

Writes random networks (PyTorch's default initialisation, fixed seeds) with the official
parameter names (npt_model.py), saved by torch.save(state_dict) in BOTH container formats, plus
input pairs and the PyTorch reference outputs, so that the C++ parity tests need no PyTorch.

  small (committed, tests/data/transfer/): encoder 3->8->16->32, decoder 35->35->17->8->3
    small_original.{legacy,zip}.pt, small_maxpool.{legacy,zip}.pt   one random network per variant
    small_pairs.npz      identity (2,300,3), pose (2,300,3), pose_maxpool (2,220,3),
                         out_original, out_maxpool (2,300,3) and their float64 evaluations
                         out_original_f64, out_maxpool_f64; all float32, metres
    tensors.{legacy,zip}.pt + tensors.npz   strided, offset, shared and non-float32 tensors with
                         their expected values (for the checkpoint reader)
    other_architecture.zip.pt   a state_dict of another network (nn.Sequential of Conv1d)
  full (--full DIR, not committed: ~24 MB per checkpoint): the full-width network
    full.{legacy,zip}.pt, full_pairs.npz (1 pair of 6890 vertices; pose_maxpool 6000 vertices)

Usage: /usr/bin/python3 tools/npt/make_fixtures.py [--out tests/data/transfer] [--full DIR]
Run with Debian's python3-torch. out_* are PyTorch's float32 outputs (the parity target);
out_*_f64 the same network evaluated in float64 from the same float32 weights and inputs.
"""

import argparse
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from npt_model import NPT, centre  # noqa: E402

SMALL_ENCODER = (8, 16, 32)


def random_body_points(count, generator, offset):
    """`count` points in a body-sized box (0.6 x 1.7 x 0.3 m), moved by `offset` metres."""
    box = torch.tensor([0.6, 1.7, 0.3])
    points = (torch.rand(count, 3, generator=generator) - 0.5) * box
    return points + torch.tensor(offset)


def make_network(encoder, maxpool, seed):
    torch.manual_seed(seed)  # PyTorch's default (Kaiming-uniform) initialisation
    return NPT(encoder, maxpool=maxpool).eval()


def transfer(model, identity, pose, dtype=torch.float32):
    """identity (B,V,3), pose (B,Vp,3), metres -> (B,V,3), metres, at the identity's place;
    computed in `dtype` (PyTorch float32 is the parity target; float64 shows its own rounding)."""
    widths = tuple(getattr(model.encoder, f"conv{i}").out_channels for i in (1, 2, 3))
    net = NPT(widths, maxpool=model.encoder.maxpool).to(dtype).eval()
    net.load_state_dict({k: v.to(dtype) for k, v in model.state_dict().items()})
    outputs = []
    with torch.no_grad():
        for i, p in zip(identity.to(dtype), pose.to(dtype)):
            lo, hi = i.min(dim=0).values, i.max(dim=0).values
            out = net(centre(p).T.unsqueeze(0), centre(i).T.unsqueeze(0))[0]
            outputs.append(out + (lo + hi) / 2)
    return torch.stack(outputs).float()


def save_both(state_dict, stem):
    torch.save(state_dict, stem + ".legacy.pt", _use_new_zipfile_serialization=False)
    torch.save(state_dict, stem + ".zip.pt")


def make_pairs(count, vertices, pose_maxpool_vertices, seed):
    g = torch.Generator().manual_seed(seed)
    identity = torch.stack([random_body_points(vertices, g, [0.3, 1.0, -0.2]) for _ in range(count)])
    pose = torch.stack([random_body_points(vertices, g, [-0.1, 0.9, 0.4]) for _ in range(count)])
    pose_maxpool = torch.stack(
        [random_body_points(pose_maxpool_vertices, g, [0.0, 1.1, 0.0]) for _ in range(count)])
    return identity, pose, pose_maxpool


def write_pairs(path, original, maxpool, identity, pose, pose_maxpool):
    np.savez(path,
             identity=identity.numpy(), pose=pose.numpy(), pose_maxpool=pose_maxpool.numpy(),
             out_original=transfer(original, identity, pose).numpy(),
             out_maxpool=transfer(maxpool, identity, pose_maxpool).numpy(),
             out_original_f64=transfer(original, identity, pose, torch.float64).numpy(),
             out_maxpool_f64=transfer(maxpool, identity, pose_maxpool, torch.float64).numpy())


def write_tensor_fixtures(out):
    """Tensors as torch.save stores views: strides, storage offsets, shared storages, dtypes."""
    base = torch.arange(20, dtype=torch.float32) * 0.5 - 3.0
    tensors = {
        "contiguous": torch.arange(6, dtype=torch.float32).reshape(2, 3),
        "transposed": torch.arange(12, dtype=torch.float32).reshape(3, 4).t(),  # stride (1, 4)
        "offset": base[5:17].reshape(3, 4),            # storage offset 5, shares `base`
        "every_other": base[1::2],                     # stride 2, offset 1, shares `base`
        "base": base,
        "scalar": torch.tensor(2.5),
        "double": torch.tensor([[1.0, -2.0], [3.5, 4.25]], dtype=torch.float64),
        "long": torch.tensor([7, -8, 9], dtype=torch.int64),
        "empty": torch.zeros(0, 3),
    }
    save_both(tensors, os.path.join(out, "tensors"))
    np.savez(os.path.join(out, "tensors.npz"), **{k: v.numpy() for k, v in tensors.items()})


def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(here, "..", "..", "tests", "data", "transfer"))
    ap.add_argument("--full", metavar="DIR", help="also write the full-width fixtures into DIR")
    ap.add_argument("--no-small", action="store_true", help="only the full-width fixtures")
    args = ap.parse_args(argv)

    if not args.no_small:
        os.makedirs(args.out, exist_ok=True)
        original = make_network(SMALL_ENCODER, False, seed=1)
        maxpool = make_network(SMALL_ENCODER, True, seed=2)
        save_both(original.state_dict(), os.path.join(args.out, "small_original"))
        save_both(maxpool.state_dict(), os.path.join(args.out, "small_maxpool"))
        write_pairs(os.path.join(args.out, "small_pairs.npz"), original, maxpool,
                    *make_pairs(2, 300, 220, seed=3))
        write_tensor_fixtures(args.out)
        torch.manual_seed(4)
        other = torch.nn.Sequential(torch.nn.Conv1d(3, 4, 1), torch.nn.ReLU(), torch.nn.Conv1d(4, 3, 1))
        torch.save(other.state_dict(), os.path.join(args.out, "other_architecture.zip.pt"))
        print(f"small fixtures in {os.path.normpath(args.out)}")

    if args.full:
        os.makedirs(args.full, exist_ok=True)
        full = make_network((64, 128, 1024), False, seed=5)
        full_maxpool = make_network((64, 128, 1024), True, seed=5)  # the same weights
        save_both(full.state_dict(), os.path.join(args.full, "full"))
        write_pairs(os.path.join(args.full, "full_pairs.npz"), full, full_maxpool,
                    *make_pairs(1, 6890, 6000, seed=6))
        print(f"full-width fixtures in {args.full}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
