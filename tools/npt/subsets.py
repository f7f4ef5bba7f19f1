"""A split of a `smplsynth generate` dataset held in memory, and training batches of vertex subsets.

NPT is pointwise apart from its instance norms, whose statistics are means over a mesh's
vertices; a random subset of a mesh's vertices estimates them closely, so the network can learn on
subsets and still run on whole meshes (evaluation always does). A training item then holds:

  identity, target  the corners of K faces drawn at random from the identity's mesh (3K points,
                    the same vertices in both, in the same order); the edge loss runs on those K
                    faces, whose corners are all present by construction;
  pose              P vertices of the pose mesh drawn without replacement (P = 3K unless asked
                    otherwise), in their own random order, so that nothing ties a pose point to an
                    identity point; or, for a fraction of the items (`aligned`), the identity's
                    3K vertex ids in the identity's order: pose point k is then the same model
                    vertex as identity point k, as in a test pair stored in the model's order.

Why both pairings: the original network pairs pose point k with identity point k, and the
instance-norm statistics of their sum depend on whether the two are the same body vertex. A
network trained only on unrelated pairs scored PMD x 1e4 of 358 on `--preset npt`'s test pairs
(stored in model order) and 68 on the same pairs with the pose mesh shuffled (docs/weights.md).

`whole_batch` gives the same pairings on whole meshes (for a GPU, where they are affordable).

Every mesh is centred on the bounding box of the whole mesh, as the NPT loader centres it, before
any subset is taken. Units are metres. Shapes: N triplets, V vertices, F faces, B items a batch.
"""

from pathlib import Path

import h5py
import numpy as np
import torch

INDEX_FORMAT = "smplsynth-dataset-index"  # root attribute `format` of DIR/dataset.h5
ROLES = ("identity", "pose", "target")


def centred(vertices):
    """vertices (N, V, 3) -> the same, each mesh moved so that its bounding-box centre is 0."""
    return vertices - (vertices.amin(dim=1, keepdim=True) + vertices.amax(dim=1, keepdim=True)) / 2


def _model_order(stored, permutation):
    """stored (N, V, 3) with stored vertex k = model vertex permutation[n, k] -> model order."""
    inverse = np.argsort(permutation, axis=1)
    return np.take_along_axis(stored, inverse[:, :, None], axis=1)


class SplitInMemory:
    """identity, pose, target: (N, V, 3) float32 tensors in the model's vertex order, each mesh
    centred on its bounding box, on whatever device they were given on (a GPU too: batches are
    gathered there); faces: (F, 3) int64 on the CPU. `read` takes a split of a dataset.h5."""

    def __init__(self, identity, pose, target, faces, path, split):
        self.identity, self.pose, self.target = centred(identity), centred(pose), centred(target)
        self.faces, self.path, self.split = faces, path, split

    @classmethod
    def read(cls, root, split):
        path = Path(root) / "dataset.h5"
        with h5py.File(path, "r") as f:
            if f.attrs.get("format") != INDEX_FORMAT:
                raise ValueError(f"{path}: not a smplsynth dataset index "
                                 f"(root attribute format must be {INDEX_FORMAT!r})")
            if split not in f:
                raise ValueError(f"{path}: no split {split!r}; it has {sorted(k for k in f if k != 'faces')}")
            faces = torch.from_numpy(f["faces"][()].astype(np.int64))
            meshes = {}
            for role in ROLES:
                group = f[f"{split}/{role}"]
                stored = group["vertices"][()]
                # The target is stored in the identity's order (it shares its permutation).
                owner = f[f"{split}/{'identity' if role == 'target' else role}"]
                if "permutation" in owner:
                    stored = _model_order(stored, owner["permutation"][()])
                meshes[role] = torch.from_numpy(np.ascontiguousarray(stored, dtype=np.float32))
        return cls(meshes["identity"], meshes["pose"], meshes["target"], faces, path, split)

    def __len__(self):
        return self.identity.shape[0]

    def _on_mesh_device(self, *indices):
        """The index tensors (drawn on the CPU, from a seeded CPU generator) on the meshes' device."""
        return [index.to(self.identity.device) for index in indices]

    def _pose_rows(self, identity_rows, count, aligned, generator):
        """(B, count) rows of each item's pose mesh: `count` random vertices in random order, or,
        with probability `aligned`, identity_rows (B, count), the identity's own vertex ids."""
        batch, vertices = identity_rows.shape[0], self.pose.shape[1]
        # The `count` smallest of V uniform numbers, in order: a random subset in random order, as
        # the first `count` of their argsort are, at a fifth of a full sort's cost.
        pose_rows = torch.rand(batch, vertices, generator=generator).topk(count, dim=1, largest=False).indices
        if aligned:
            if count != identity_rows.shape[1]:
                raise ValueError(f"aligned pose points need as many pose points as identity points "
                                 f"({identity_rows.shape[1]})")
            same = torch.rand(batch, generator=generator) < aligned
            pose_rows = torch.where(same[:, None], identity_rows, pose_rows)
        return pose_rows

    def subset_batch(self, indices, faces_per_item, generator, pose_points=0, aligned=0.0):
        """indices: B triplet numbers -> dict of identity, target (B, 3F, 3), pose (B, Vp, 3) and
        faces (B, F, 3) indexing identity's points, with F = faces_per_item and Vp = pose_points
        (0: 3F); each item's pose points are the identity's vertex ids with probability `aligned`
        (which needs Vp = 3F); draws from generator."""
        indices = torch.as_tensor(indices)
        batch, points = indices.shape[0], 3 * faces_per_item
        chosen = torch.randint(self.faces.shape[0], (batch, faces_per_item), generator=generator)
        corners = self.faces[chosen].reshape(batch, points)                       # (B, 3F) vertex ids
        rows = indices[:, None]
        pose_rows = self._pose_rows(corners, pose_points or points, aligned, generator)
        local = torch.arange(points).reshape(1, faces_per_item, 3).expand(batch, -1, -1)
        rows, corners, pose_rows = self._on_mesh_device(rows, corners, pose_rows)
        return {"identity": self.identity[rows, corners], "target": self.target[rows, corners],
                "pose": self.pose[rows, pose_rows], "faces": local}

    def whole_batch(self, indices, generator, aligned=0.0):
        """indices: B triplet numbers -> dict of whole meshes identity, target, pose (B, V, 3) and
        faces (B, F, 3): identity and target in the model's order, the pose mesh in a random order
        of its own (the NPT loader's shuffle; shuffling the identity too would change nothing, the
        network being equivariant to it) or, with probability `aligned`, in the model's order."""
        indices = torch.as_tensor(indices)
        batch, vertices = indices.shape[0], self.pose.shape[1]
        model_order = torch.arange(vertices).expand(batch, -1)
        pose_rows = self._pose_rows(model_order, vertices, aligned, generator)
        indices, pose_rows = self._on_mesh_device(indices, pose_rows)
        return {"identity": self.identity[indices], "target": self.target[indices],
                "pose": self.pose[indices[:, None], pose_rows], "faces": self.faces.expand(batch, -1, -1)}
