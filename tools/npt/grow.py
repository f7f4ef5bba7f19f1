#!/usr/bin/python3
"""Widen trained NPT weights to larger encoder widths without changing what the network computes.

    /usr/bin/python3 tools/npt/grow.py SMALL.pt --widths 64,128,256 --out GROWN.pt [--seed 0]

Every channel the wider network adds gets fresh incoming weights (N(0, 0.02), zero bias, the
trainer's initialisation) and zero outgoing weights, so the grown network's output is the small
one's to rounding (Net2Net's "function-preserving" widening, Chen et al. 2016, with zeros in
place of copies). Instance norms are per channel, so a new channel cannot move an old one's
statistics. Training then moves the outgoing weights off zero and the new channels start to
contribute; `train.py --init GROWN.pt --widths ...` continues from it.

The one reordering: the decoder's input is [pose features; identity xyz], so the xyz channels
move from C3_small..C3_small+2 to C3..C3+2 and the new feature channels go between.
"""

import argparse
import sys

import torch

from npt_model import NPT
from train import parse_widths


def encoder_widths_of(state):
    """The (C1, C2, C3) of an NPT state_dict."""
    return tuple(state[f"encoder.conv{k}.weight"].shape[0] for k in (1, 2, 3))


def grow(small_state, widths, seed=0):
    """small_state: an NPT state_dict; widths: encoder widths ≥ the small ones -> a wider state_dict."""
    small_widths = encoder_widths_of(small_state)
    if any(w < s for w, s in zip(widths, small_widths)):
        raise ValueError(f"--widths {widths}: each must be at least the weights' {small_widths}")
    grown = NPT(widths).state_dict()  # the variants' parameters have the same shapes
    generator = torch.Generator().manual_seed(seed)
    out = {}
    for key, big in grown.items():
        small = small_state[key]
        if key.endswith(".bias"):
            value = torch.zeros_like(big)
            value[: small.shape[0]] = small
        else:
            # Conv1d weights: (out, in, 1). New rows: fresh; new columns of old rows: zero.
            value = torch.zeros_like(big)
            fresh = torch.empty(big.shape).normal_(0.0, 0.02, generator=generator)
            out_small, in_small = small.shape[0], small.shape[1]
            value[out_small:] = fresh[out_small:]
            if key == "decoder.conv1.weight":
                c3_small, c3 = small_widths[2], widths[2]
                value[:out_small, :c3_small] = small[:, :c3_small]
                value[:out_small, c3:c3 + 3] = small[:, c3_small:c3_small + 3]
            else:
                value[:out_small, :in_small] = small
        out[key] = value
    return out


def main():
    ap = argparse.ArgumentParser(description="Widen NPT weights, keeping their function (module docstring).")
    ap.add_argument("weights", help="a torch.save(state_dict) file (model.pt)")
    ap.add_argument("--widths", type=parse_widths, required=True, help="encoder widths C1,C2,C3 of the result")
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=0, help="seed of the new channels' weights")
    args = ap.parse_args()
    try:
        small = torch.load(args.weights, map_location="cpu")
        torch.save(grow(small, args.widths, args.seed), args.out)
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"{ap.prog}: error: {e}")


if __name__ == "__main__":
    main()
