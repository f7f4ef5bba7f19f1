#!/usr/bin/env python3
"""PyTorch peer benchmark for smplsynth's NPT transfer network (`smplsynth bench transfer`).

The network is tools/npt/npt_model.py (the official architecture and names) at full width
(6,054,941 parameters), random weights N(0, 0.02^2) as the authors initialise convolutions, in
eval mode under torch.no_grad(), float32 on the CPU. Inputs are random points in a body-sized box
(0.6 x 1.7 x 0.3 m), V = 6890 per mesh, centred on their bounding boxes like NPT's inputs; the
output is moved back to the identity's box centre, as smplsynth does. So both sides do the same
work per pair.

Measures, like the C++ side: seconds per pair at batch 1, pairs/s at each --batch, and the
process's peak resident memory (getrusage ru_maxrss).

Output: human-readable lines, a '#' line with the torch version and BLAS, then machine lines
`pairs_per_s_batchB=X`, `seconds_per_pair=X` (the first batch size) and `peak_rss_mb=X`.

Run it with Debian's interpreter (/usr/bin/python3, package python3-torch).
"""

import argparse
import os
import resource
import sys
import time

import torch

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "npt"))
sys.path.insert(0, here)
from npt_model import NPT, parameter_count  # noqa: E402
from torch_lbs import blas_backend  # noqa: E402

BOX = torch.tensor([0.6, 1.7, 0.3])


def random_meshes(batch, vertices, generator):
    """(B, V, 3) points in a body-sized box, metres."""
    return (torch.rand(batch, vertices, 3, generator=generator) - 0.5) * BOX


def transfer(net, identity, pose):
    """identity (B, V, 3), pose (B, Vp, 3), metres -> (B, V, 3) at the identity's box centre."""
    def centre_of(x):
        return (x.min(dim=1, keepdim=True).values + x.max(dim=1, keepdim=True).values) / 2
    id_centre = centre_of(identity)
    out = net((pose - centre_of(pose)).transpose(1, 2), (identity - id_centre).transpose(1, 2))
    return out + id_centre


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--vertices", type=int, default=6890)
    ap.add_argument("--batch", default="1,4,8", help="batch sizes, comma-separated")
    ap.add_argument("--seconds", type=float, default=3.0, help="how long to measure each batch size")
    ap.add_argument("--variant", choices=("original", "maxpool"), default="original")
    args = ap.parse_args(argv)
    batches = [int(b) for b in args.batch.split(",")]
    if args.threads < 1 or args.vertices < 1 or min(batches) < 1 or args.seconds < 0:
        ap.error("--threads, --vertices and batch sizes must be >= 1, --seconds >= 0")

    torch.set_num_threads(args.threads)
    info, libs = blas_backend()
    print(f"# torch {torch.__version__}, BLAS_INFO={info}, loaded: {', '.join(libs) or 'none found'}, "
          f"mkldnn={torch.backends.mkldnn.is_available()}, threads={torch.get_num_threads()}")

    torch.manual_seed(1)
    net = NPT(maxpool=args.variant == "maxpool").eval()
    with torch.no_grad():
        for p in net.parameters():
            p.normal_(0.0, 0.02)
    print(f"network:    NPT {args.variant}, {parameter_count(net)} parameters (random, N(0, 0.02^2))")
    print(f"pair:       identity {args.vertices} vertices, pose {args.vertices} vertices")
    print(f"threads:    {args.threads}")

    g = torch.Generator().manual_seed(2)
    results = []
    with torch.no_grad():
        for b in batches:
            identity, pose = random_meshes(b, args.vertices, g), random_meshes(b, args.vertices, g)
            transfer(net, identity, pose)  # warm-up
            calls, timed = 0, 0.0
            while timed < args.seconds or calls < 2:
                start = time.perf_counter()
                out = transfer(net, identity, pose)
                timed += time.perf_counter() - start
                calls += 1
            per_pair = timed / (calls * b)
            results.append((b, per_pair))
            print(f"batch {b:<3d}: {per_pair:.3f} s per pair, {1 / per_pair:.2f} pairs/s "
                  f"({calls} calls, {timed:.2f} s; checksum {float(out.sum()):.3f})")
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux
    print(f"peak RSS:   {rss:.0f} MB")
    for b, per_pair in results:
        print(f"pairs_per_s_batch{b}={1 / per_pair:.4f}")
    print(f"seconds_per_pair={results[0][1]:.4f}")
    print(f"peak_rss_mb={rss:.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
