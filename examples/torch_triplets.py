#!/usr/bin/python3
"""A PyTorch Dataset of triplets made on the fly by `import smplsynth` (docs/python.md): no dataset
on disk. It yields what examples/torch_dataset.py yields for a generated dataset.h5:

    identity_vertices  (V, 3) float32  identity i in pose p1
    pose_vertices      (V, 3) float32  identity j in pose p2
    target_vertices    (V, 3) float32  identity i in pose p2 (ground truth), identity's vertex order
    faces              (F, 3) int64    0-based, indexing identity_vertices (and target_vertices)

each mesh centred on its bounding box, with NPT's on-the-fly vertex shuffling when
`shuffle_points=True` (identity and target share one permutation, the pose mesh gets another).
Before centring and shuffling, item k is bit for bit triplet k of `smplsynth generate` with the
same plan options (`smplsynth.Triplets`).

Workers. The Triplets built here (which loads the model and draws the plan's betas and poses:
0.2-0.5 s for the default plan) is inherited by DataLoader workers that are forked (Linux's
default), so they start at once; items are only read from it, one call at a time. A Triplets is
not picklable: a dataset pickled for spawned workers carries the plan options instead, and each
such process builds its own on its first item. DataLoader sets one thread in each worker, which
smplsynth's OpenMP loops follow (smplsynth.set_threads in a worker_init_fn gives a worker more).
Batch with `collate_fn=collate_triplets` (examples/torch_dataset.py) so that unshuffled
faces are not copied into every item.

Demo:  PYTHONPATH=build/release/python /usr/bin/python3 examples/torch_triplets.py
           [--preset npt] [--split train] [--batch 4] [--workers 2] [--shuffle-points]
"""

import argparse
import sys

import smplsynth
import torch
from torch.utils.data import Dataset

# examples/torch_dataset.py, beside this file
from torch_dataset import add_demo_options, npt_item, print_one_batch


class OnTheFlyTriplets(Dataset):
    """Triplets of one split of a plan; `plan` takes smplsynth.Triplets' keyword options."""

    def __init__(self, split="train", shuffle_points=False, **plan):
        self.options = dict(plan, split=split)
        self.shuffle_points = shuffle_points
        self._triplets = smplsynth.Triplets(**self.options)  # checks the options, in the caller
        self.length = len(self._triplets)
        self.faces = torch.from_numpy(self._triplets.faces.astype("int64"))  # (F, 3), model order

    def __getstate__(self):
        return dict(self.__dict__, _triplets=None)  # rebuilt from the options where unpickled

    def __len__(self):
        return self.length

    def __getitem__(self, n):
        if self._triplets is None:
            self._triplets = smplsynth.Triplets(**self.options)
        item = self._triplets[n]
        identity = item["identity"]
        return npt_item(identity["vertices"], item["pose"]["vertices"], item["target"]["vertices"],
                        identity.get("permutation"), self.faces, self.shuffle_points)


def main():
    ap = argparse.ArgumentParser(description="Print the shapes of one batch of triplets made on the fly.")
    ap.add_argument("--preset", default=None, help="npt: the NPT protocol (as `smplsynth generate`)")
    add_demo_options(ap)
    args = ap.parse_args()
    try:
        dataset = OnTheFlyTriplets(args.split, shuffle_points=args.shuffle_points, preset=args.preset)
    except ValueError as e:
        sys.exit(f"{ap.prog}: error: {e}")
    print_one_batch(dataset, args, f"split {args.split!r} of the {args.preset or 'default'} plan: "
                                   f"{len(dataset)} triplets")


if __name__ == "__main__":
    main()
