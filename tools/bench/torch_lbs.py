#!/usr/bin/env python3
"""PyTorch peer benchmark for smplsynth's batched SMPL forward pass (LBS).

A from-scratch, smplx-style batched linear blend skinning in PyTorch, following
docs/design.md section 4:

    v_shaped = v_template + shapedirs . betas            (einsum)
    J        = J_regressor . v_shaped                     (dense (24, V))
    R_j      = Rodrigues(pose_j)                          (batched)
    feature  = (R_1..R_23 - I) flattened, joint-major, row-major 3x3 (207 values)
    v_posed  = v_shaped + feature @ posedirs              (ONE batched matmul, posedirs (207, 3V))
    G_j      = G_parent . [R_j | J_j - J_parent]          (kinematic chain)
    A_j      = G_j with translation t - R_global . J_j
    T_v      = sum_j w_vj A_j                             (dense weights (V, 24), one matmul)
    v        = T_v . [v_posed; 1] + transl

The model is random at SMPL size (V=6890, 10 betas, dense posedirs, 4 nonzero
skinning weights per vertex stored dense, dense J_regressor), so no model file
is needed. Everything is float32 under torch.no_grad().

Output: a few human-readable lines, a '#' line with the torch version and BLAS
backend, and a final line exactly `bodies_per_s=N`.

Run it with Debian's interpreter (/usr/bin/python3, package python3-torch).
"""

import argparse
import re
import sys
import time

import torch

NUM_JOINTS = 24
NUM_VERTS = 6890
NUM_BETAS = 10
PARENTS = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21]


def make_random_model(num_verts=NUM_VERTS, num_betas=NUM_BETAS, seed=0, dtype=torch.float32):
    """A random model with SMPL's array shapes (posedirs already reshaped to (207, 3V))."""
    g = torch.Generator().manual_seed(seed)
    v_template = (torch.rand(num_verts, 3, generator=g, dtype=dtype) - 0.5) * torch.tensor([0.6, 1.7, 0.3], dtype=dtype)
    shapedirs = torch.randn(num_verts, 3, num_betas, generator=g, dtype=dtype) * 0.01
    posedirs = torch.randn((NUM_JOINTS - 1) * 9, num_verts * 3, generator=g, dtype=dtype) * 0.005

    # Skinning weights: 4 nonzeros per vertex, rows sum to 1, stored dense (V, 24).
    weights = torch.zeros(num_verts, NUM_JOINTS, dtype=dtype)
    idx = torch.stack([torch.randperm(NUM_JOINTS, generator=g)[:4] for _ in range(num_verts)])
    w = torch.rand(num_verts, 4, generator=g, dtype=dtype) + 0.05
    weights.scatter_(1, idx, w / w.sum(dim=1, keepdim=True))

    # Joint regressor: dense (24, V), non-negative rows summing to 1.
    j_reg = torch.rand(NUM_JOINTS, num_verts, generator=g, dtype=dtype)
    j_reg = j_reg / j_reg.sum(dim=1, keepdim=True)

    return {
        "v_template": v_template,
        "shapedirs": shapedirs,
        "posedirs": posedirs,
        "weights": weights,
        "J_regressor": j_reg,
        "parents": PARENTS,
    }


def rodrigues(axis_angle, eps=1e-8):
    """(B·J, 3) axis-angle -> (B·J, 3, 3) rotation matrices, R = I + sin(t) K + (1 - cos(t)) K^2."""
    n = axis_angle.shape[0]
    angle = torch.linalg.norm(axis_angle + eps, dim=1, keepdim=True)  # (B·J, 1); eps keeps 0 finite
    axis = axis_angle / angle
    s = torch.sin(angle).unsqueeze(-1)  # (B·J, 1, 1)
    c = torch.cos(angle).unsqueeze(-1)
    x, y, z = axis[:, 0], axis[:, 1], axis[:, 2]
    zero = torch.zeros_like(x)
    k = torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], dim=1).view(n, 3, 3)
    eye = torch.eye(3, dtype=axis_angle.dtype, device=axis_angle.device).unsqueeze(0)
    return eye + s * k + (1.0 - c) * torch.bmm(k, k)


def rigid_chain(rot, joints, parents):
    """rot (B, 24, 3, 3), joints (B, 24, 3) -> posed joints (B, 24, 3), A (B, 24, 4, 4)."""
    b, nj = joints.shape[:2]
    parent_idx = torch.tensor([max(p, 0) for p in parents], device=joints.device)
    rel = joints.clone()
    rel[:, 1:] = joints[:, 1:] - joints[:, parent_idx[1:]]

    local = torch.zeros(b, nj, 4, 4, dtype=joints.dtype, device=joints.device)
    local[:, :, :3, :3] = rot
    local[:, :, :3, 3] = rel
    local[:, :, 3, 3] = 1.0

    chain = [local[:, 0]]
    for j in range(1, nj):
        chain.append(torch.matmul(chain[parents[j]], local[:, j]))
    g = torch.stack(chain, dim=1)  # (B, 24, 4, 4) global transforms

    posed_joints = g[:, :, :3, 3]
    a = g.clone()
    # translation t - R_global . J_j: moves rest-pose joint j to its posed place
    a[:, :, :3, 3] = posed_joints - torch.einsum("bjik,bjk->bji", g[:, :, :3, :3], joints)
    return posed_joints, a


def lbs(model, betas, pose, transl):
    """betas (B, 10), pose (B, 72) axis-angle, transl (B, 3) -> vertices (B, V, 3), joints (B, 24, 3)."""
    b = betas.shape[0]
    v_template = model["v_template"]
    nv = v_template.shape[0]

    v_shaped = v_template + torch.einsum("bl,vkl->bvk", betas, model["shapedirs"])
    joints = torch.einsum("jv,bvk->bjk", model["J_regressor"], v_shaped)

    rot = rodrigues(pose.reshape(-1, 3)).view(b, NUM_JOINTS, 3, 3)
    eye = torch.eye(3, dtype=rot.dtype, device=rot.device)
    feature = (rot[:, 1:] - eye).reshape(b, (NUM_JOINTS - 1) * 9)
    v_posed = v_shaped + torch.matmul(feature, model["posedirs"]).view(b, nv, 3)

    posed_joints, a = rigid_chain(rot, joints, model["parents"])

    w = model["weights"].unsqueeze(0).expand(b, -1, -1)  # (B, V, 24), dense as in smplx
    t = torch.matmul(w, a.reshape(b, NUM_JOINTS, 16)).view(b, nv, 4, 4)
    verts = torch.einsum("bvik,bvk->bvi", t[:, :, :3, :3], v_posed) + t[:, :, :3, 3]
    return verts + transl.unsqueeze(1), posed_joints + transl.unsqueeze(1)


def blas_backend():
    cfg = torch.__config__.show()
    m = re.search(r"BLAS_INFO=([^,\s]+)", cfg)
    info = m.group(1) if m else "unknown"
    libs = set()
    try:
        with open("/proc/self/maps") as f:
            for line in f:
                path = line.split()[-1] if len(line.split()) >= 6 else ""
                if re.search(r"(blas|lapack|mkl)[^/]*\.so", path):
                    libs.add(path)
    except OSError:
        pass
    return info, sorted(libs)


def random_inputs(b, g, dtype=torch.float32):
    pose = (torch.rand(b, NUM_JOINTS * 3, generator=g, dtype=dtype) * 2 - 1) * 0.5
    betas = (torch.rand(b, NUM_BETAS, generator=g, dtype=dtype) * 2 - 1) * 2.0
    transl = torch.rand(b, 3, generator=g, dtype=dtype) - 0.5
    return betas, pose, transl


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seconds", type=float, default=5.0)
    args = ap.parse_args(argv)
    if args.batch < 1 or args.threads < 1 or args.seconds <= 0:
        ap.error("--batch and --threads must be >= 1, --seconds > 0")

    torch.set_num_threads(args.threads)
    info, libs = blas_backend()
    print(f"# torch {torch.__version__}, BLAS_INFO={info}, loaded: {', '.join(libs) or 'none found'}, "
          f"threads={torch.get_num_threads()}")
    if any("/blas/libblas.so" in lib for lib in libs):
        # Debian's python3-torch links libblas.so.3; without an optimised provider installed
        # (e.g. libopenblas0-pthread) that is the netlib reference BLAS: single-threaded, slow.
        print("# note: reference (netlib) BLAS loaded; PyTorch is not at its best "
              "(install libopenblas0-pthread, or put its libblas.so.3 on LD_LIBRARY_PATH)")

    model = make_random_model()
    g = torch.Generator().manual_seed(1)
    b = args.batch
    with torch.no_grad():
        for _ in range(3):  # warm-up
            lbs(model, *random_inputs(b, g))
        iters = 0
        start = time.perf_counter()
        elapsed = 0.0
        while elapsed < args.seconds:
            verts, _ = lbs(model, *random_inputs(b, g))
            iters += 1
            elapsed = time.perf_counter() - start
        checksum = float(verts.sum())

    rate = iters * b / elapsed
    print(f"torch LBS: V={NUM_VERTS}, betas={NUM_BETAS}, batch={b}, threads={args.threads}, float32, dense posedirs/weights")
    print(f"{iters} batches ({iters * b} bodies) in {elapsed:.2f} s, {elapsed / iters * 1e3:.1f} ms/batch "
          f"(last-batch checksum {checksum:.3f})")
    print(f"bodies_per_s={int(round(rate))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
