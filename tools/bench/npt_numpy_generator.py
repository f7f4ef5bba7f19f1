#!/usr/bin/python3
"""Numpy peer for `smplsynth bench generate --layout npt-obj`: the NPT authors' data generator.

A re-creation of the generator released with NPT (Wang et al., CVPR 2020; docs/design.md §5, §6),
kept to its algorithm so that its speed is the peer's:

* one body at a time through a numpy SMPL forward pass in the style of the widely copied
  smpl_np port of smpl_webuser: shapedirs.dot(betas), J_regressor.dot, batched Rodrigues,
  posedirs.dot(lrotmin) (always computed, even for all-zero posedirs), the kinematic chain as a
  Python loop of 4x4 products, np.tensordot of the weights with the transforms, one batched
  np.matmul for the skinning; float64, as the official SMPL arrays are;
* poses from the released sampling rules (below), in its draw order, so the same poses:
  `random.seed(pose)`, each component `random.uniform` in degrees then math.radians; poses
  0-399 from the main table, 400-799 from the "straight" one; betas
  `np.random.seed(10 * identity)`, `(np.random.rand(10) - 0.5) * 8`;
* every (identity, pose) mesh written as its own OBJ with Python `file.write('v %f %f %f\\n')`
  and `'f %d %d %d\\n'` loops, identity-major, pose-minor, as the release does. Files are named
  id{i}_{p}.obj (the name NPT-family loaders read, and smplsynth's npt-obj layout) rather than
  the release's {i}_{p}.obj.

It reads the SMPL-layout npz given by --model (smplsynth's default body: no SMPL download needed).
Output: human-readable lines, a '#' line with the numpy version and BLAS, then
`bodies_per_s=N` (the forward pass alone), `synced_meshes_per_s=N` (until an os.sync() after
the last file, which the release does not do, returns) and, last, `meshes_per_s=N` (sampling,
forward and OBJ writing, as the release runs: files left in the page cache). Run it with Debian's interpreter (/usr/bin/python3).
"""

import argparse
import math
import os
import random
import re
import sys
import time
from pathlib import Path

THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
POSES_PER_IDENTITY = 800  # the release's loop: for identity: for pose in range(800)


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", required=True, help="SMPL-layout .npz (e.g. share/smplsynth/default_body.npz)")
    ap.add_argument("--out", required=True, type=Path, help="folder for the OBJ files (created)")
    ap.add_argument("--count", type=int, default=200, help="meshes to write (default 200)")
    ap.add_argument("--threads", type=int, default=2, help="BLAS/OpenMP threads (default 2)")
    args = ap.parse_args(argv)
    if args.count < 1 or args.threads < 1:
        ap.error("--count and --threads must be >= 1")
    return args


if __name__ == "__main__":
    ARGS = parse_args()
    for variable in THREAD_VARIABLES:  # must precede the first numpy import to take effect
        os.environ[variable] = str(ARGS.threads)

import numpy as np  # noqa: E402

# ---------------------------------------------------------------------------------------------
# The released sampling rules (degrees). Per SMPL joint: (x, y, z), each a (lo, hi) uniform draw,
# a fixed number, or the name of a draw shared with other components (SHARED_DRAWS, drawn on first
# use). The joints are listed in the release's draw order, so that a pose id gives the release's
# very pose. Joints not listed (the feet, 10 and 11) stay 0.
# ---------------------------------------------------------------------------------------------
SHARED_DRAWS = {"arm_y_l": (-30, 30), "arm_z_l": (-30, 30), "arm_y_r": (-30, 30), "arm_z_r": (-30, 30),
                "neck": (-1, 1), "spine": (-1, 1)}
MAIN_TABLE = {
    13: (0, "arm_y_l", "arm_z_l"), 16: (0, "arm_y_l", "arm_z_l"),    # left collar = shoulder
    18: (0, (-60, 0), 0), 20: ((-20, 20),) * 3, 22: ((-5, 5), (0, 10), (-10, 0)),  # elbow, wrist, hand
    14: (0, "arm_y_r", "arm_z_r"), 17: (0, "arm_y_r", "arm_z_r"),    # right collar = shoulder
    19: (0, (0, 60), 0), 21: ((-20, 20),) * 3, 23: ((-5, 5), (-10, 0), (0, 10)),
    1: ((-90, 0), 0, (0, 40)), 4: ((0, 100), 0, 0), 7: ((-10, 10), (-10, 10), (-1, 1)),   # left leg
    2: ((-90, 0), 0, (-40, 0)), 5: ((0, 100), 0, 0), 8: ((-10, 10), (-10, 10), (-1, 1)),  # right leg
    15: ("neck",) * 3, 12: ("neck",) * 3,                            # head, neck: one draw
    9: ("spine",) * 3, 6: ("spine",) * 3, 3: ("spine",) * 3,         # spine3..1: one draw
    0: ((-2, 2), (-2, 2), (-2, 2)),                                  # pelvis
}
STRAIGHT_TABLE = {**MAIN_TABLE,  # same keys, same order
                  20: ((-10, 10),) * 3, 21: ((-10, 10),) * 3,
                  1: ((-90, 0), 0, (0, 5)), 4: ((0, 10), 0, 0), 7: ((-10, 20), (-10, 10), (-1, 1)),
                  2: ((-90, 0), 0, (-5, 0)), 5: ((0, 10), 0, 0)}


def uniform_radians(lo, hi):
    return math.radians(random.uniform(lo, hi))


def random_pose(pose_id):
    """Pose `pose_id` (24, 3) axis-angle radians: random.seed(pose_id), then the table's draws."""
    random.seed(pose_id)
    table = MAIN_TABLE if pose_id < POSES_PER_IDENTITY // 2 else STRAIGHT_TABLE
    shared = {}
    pose = np.zeros((24, 3))
    for joint, axes in table.items():
        for axis, rule in enumerate(axes):
            if isinstance(rule, str):
                if rule not in shared:
                    shared[rule] = uniform_radians(*SHARED_DRAWS[rule])
                pose[joint, axis] = shared[rule]
            else:
                pose[joint, axis] = uniform_radians(*rule) if isinstance(rule, tuple) else math.radians(rule)
    return pose


def random_betas(identity):
    """Betas (10,) of identity `identity`, uniform in [-4, 4): np.random.seed(10 * identity)."""
    np.random.seed(identity * 10)
    return (np.random.rand(10) - 0.5) * 8


# ---------------------------------------------------------------------------------------------
# Forward pass, one body at a time
# ---------------------------------------------------------------------------------------------

class NumpySmpl:
    """SMPL arrays of an npz (float64) and the per-body forward pass of the released generator."""

    def __init__(self, path):
        z = np.load(path)
        try:
            self.v_template = z["v_template"].astype(np.float64)   # (V, 3)
            self.shapedirs = z["shapedirs"].astype(np.float64)     # (V, 3, 10)
            self.posedirs = z["posedirs"].astype(np.float64)       # (V, 3, 207)
            self.J_regressor = z["J_regressor"].astype(np.float64)  # (24, V), dense in the npz
            self.weights = z["weights"].astype(np.float64)         # (V, 24)
            self.faces = z["f"].astype(np.int64)                   # (F, 3), 0-based
            kintree = z["kintree_table"].astype(np.int64)          # (2, 24)
        except KeyError as e:
            sys.exit(f"{path}: error: not an SMPL-layout npz, missing array {e} (has {z.files})")
        column = {int(joint): c for c, joint in enumerate(kintree[1])}
        self.parent = {c: column[int(kintree[0, c])] for c in range(1, kintree.shape[1])}

    def vertices(self, betas, pose):
        """betas (10,), pose (24, 3) radians -> vertices (V, 3), metres."""
        v_shaped = self.shapedirs.dot(betas) + self.v_template
        joints = self.J_regressor.dot(v_shaped)                     # (24, 3)
        rot = rodrigues(pose.reshape(-1, 1, 3))                     # (24, 3, 3)
        lrotmin = (rot[1:] - np.eye(3)).ravel()                     # (207,)
        v_posed = v_shaped + self.posedirs.dot(lrotmin)
        chain = np.empty((24, 4, 4))
        chain[0] = with_zeros(np.hstack((rot[0], joints[0].reshape(3, 1))))
        for j in range(1, 24):
            p = self.parent[j]
            chain[j] = chain[p].dot(with_zeros(np.hstack((rot[j], (joints[j] - joints[p]).reshape(3, 1)))))
        # Remove the rest-pose joint positions: the translation becomes t_j - R_j^global . J_j.
        rest = np.matmul(chain, np.hstack((joints, np.zeros((24, 1)))).reshape(24, 4, 1))
        chain = chain - np.dstack((np.zeros((24, 4, 3)), rest))
        per_vertex = np.tensordot(self.weights, chain, axes=[[1], [0]])  # (V, 4, 4)
        homogeneous = np.hstack((v_posed, np.ones((v_posed.shape[0], 1))))
        return np.matmul(per_vertex, homogeneous.reshape(-1, 4, 1)).reshape(-1, 4)[:, :3]


def rodrigues(r):
    """(J, 1, 3) axis-angle -> (J, 3, 3): R = cos I + (1 - cos) r r^T + sin [r]x, r the unit axis."""
    theta = np.maximum(np.linalg.norm(r, axis=(1, 2), keepdims=True), np.finfo(np.float64).tiny)
    r_hat = r / theta
    cos, zero = np.cos(theta), np.zeros(theta.shape[0])
    cross = np.dstack([zero, -r_hat[:, 0, 2], r_hat[:, 0, 1],
                       r_hat[:, 0, 2], zero, -r_hat[:, 0, 0],
                       -r_hat[:, 0, 1], r_hat[:, 0, 0], zero]).reshape(-1, 3, 3)
    outer = np.matmul(np.transpose(r_hat, (0, 2, 1)), r_hat)
    return cos * np.eye(3) + (1 - cos) * outer + np.sin(theta) * cross


def with_zeros(m):
    """(3, 4) -> (4, 4) with a [0, 0, 0, 1] row."""
    return np.vstack((m, np.array([[0.0, 0.0, 0.0, 1.0]])))


def save_obj(path, vertices, faces):
    """The release's OBJ writer: one formatted write per line, 1-based faces."""
    file = open(path, "w")
    for v in vertices:
        file.write("v %f %f %f\n" % (v[0], v[1], v[2]))
    for f in faces + 1:
        file.write("f %d %d %d\n" % (f[0], f[1], f[2]))
    file.close()


def blas_libraries():
    """Paths of the BLAS/LAPACK libraries this process has loaded."""
    with open("/proc/self/maps") as maps:
        return sorted({line.split()[-1] for line in maps if re.search(r"(blas|lapack|mkl)[^/]*\.so", line)})


def main(args):
    model = NumpySmpl(args.model)
    args.out.mkdir(parents=True, exist_ok=True)
    blas = ", ".join(blas_libraries()) or "none found"
    print(f"# numpy {np.__version__}, threads={args.threads}, BLAS loaded: {blas}")

    forward_s = 0.0
    start = time.perf_counter()
    for n in range(args.count):
        identity, pose_id = divmod(n, POSES_PER_IDENTITY)
        betas, pose = random_betas(identity), random_pose(pose_id)
        t0 = time.perf_counter()
        vertices = model.vertices(betas, pose)
        forward_s += time.perf_counter() - t0
        save_obj(args.out / f"id{identity}_{pose_id}.obj", vertices, model.faces)
    total_s = time.perf_counter() - start
    os.sync()  # not part of the release; it tells how long the bytes take to reach the disk
    synced_s = time.perf_counter() - start

    print(f"numpy NPT generator: V={model.v_template.shape[0]}, float64, one body at a time, "
          f"{args.count} meshes in {args.out}")
    print(f"{total_s:.2f} s in all ({total_s / args.count * 1e3:.1f} ms/mesh), "
          f"of which forward {forward_s:.2f} s ({forward_s / args.count * 1e3:.2f} ms/body)")
    print(f"then {synced_s - total_s:.2f} s until os.sync() returned")
    print(f"bodies_per_s={int(round(args.count / forward_s))}")
    print(f"synced_meshes_per_s={int(round(args.count / synced_s))}")
    print(f"meshes_per_s={int(round(args.count / total_s))}")
    return 0


if __name__ == "__main__":
    sys.exit(main(ARGS))
