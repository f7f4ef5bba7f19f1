"""The independent references the Python tests check smplsynth against: the SMPL family's forward
pass in float64 numpy, for any kinematic tree (SMPL's 24 joints, SMPL-X's 55, ...), written from
docs/design.md §4 (the reference smplx `lbs`) and sharing no code with the C++ one, and an
assert_near that names the failing index.
"""

import numpy as np

NUM_JOINTS = 24  # SMPL's


def load_model(path):
    """The model arrays of an npz as float64, parents (J,) with -1 at the root, faces (F, 3) int64."""
    z = np.load(path)
    needed = ("v_template", "shapedirs", "posedirs", "J_regressor", "weights", "kintree_table", "f")
    missing = [k for k in needed if k not in z.files]
    if missing:
        raise ValueError(f"{path}: missing SMPL arrays {missing} (has {z.files})")
    model = {k: z[k].astype(np.float64) for k in needed[:5]}
    kintree = z["kintree_table"].astype(np.int64)
    J = kintree.shape[1]
    if model["J_regressor"].shape != (J, model["v_template"].shape[0]):
        raise ValueError(f"{path}: J_regressor must be a dense (J, V) array, got {model['J_regressor'].shape}")
    if not (kintree[1] == np.arange(J)).all():
        raise ValueError(f"{path}: kintree_table row 1 must be 0..J-1")
    model["parents"] = np.where(kintree[0] == 2**32 - 1, -1, kintree[0])  # uint32 -1 at the root
    model["faces"] = z["f"].astype(np.int64)
    return model


def rodrigues(axis_angle):
    """(J, 3) axis-angle radians -> (J, 3, 3), R = I + sin(t) K + (1 - cos(t)) K², K = [axis]x."""
    theta = np.linalg.norm(axis_angle, axis=1)
    rot = np.tile(np.eye(3), (len(axis_angle), 1, 1))
    moving = theta > 0
    axis = axis_angle[moving] / theta[moving, None]
    k = np.zeros((len(axis), 3, 3))
    k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -axis[:, 2], axis[:, 1], -axis[:, 0]
    k = k - k.transpose(0, 2, 1)
    t = theta[moving, None, None]
    rot[moving] += np.sin(t) * k + (1 - np.cos(t)) * (k @ k)
    return rot


def lbs(model, betas, pose):
    """betas (K,), pose (3J,) radians -> vertices (V, 3), posed joints (J, 3), metres."""
    betas, pose = np.asarray(betas, np.float64), np.asarray(pose, np.float64)
    J = len(model["parents"])
    # 1. shape blend: (V, 3, K) · (K,) -> (V, 3); rest joints (J, V) · (V, 3)
    v_shaped = model["v_template"] + model["shapedirs"] @ betas
    joints = model["J_regressor"] @ v_shaped
    # 2. rotations and pose blend: feature = (R_1..R_{J-1} - I), joint-major, row-major (9(J-1),)
    rot = rodrigues(pose.reshape(J, 3))
    v_posed = v_shaped + model["posedirs"] @ (rot[1:] - np.eye(3)).reshape(-1)
    # 3. kinematic chain: G_j = G_parent · [R_j | J_j - J_parent]
    chain = np.zeros((J, 4, 4))
    for j, parent in enumerate(model["parents"]):
        local = np.eye(4)
        local[:3, :3] = rot[j]
        local[:3, 3] = joints[j] - (joints[parent] if parent >= 0 else 0.0)
        chain[j] = local if parent < 0 else chain[parent] @ local
    # 4. A_j: G_j with translation t - R_global · J_j; per-vertex T = Σ_j w_vj A_j (V, 3, 4)
    a = chain[:, :3, :].copy()
    a[:, :, 3] -= np.einsum("jik,jk->ji", chain[:, :3, :3], joints)
    t = np.einsum("vj,jab->vab", model["weights"], a)
    vertices = np.einsum("vab,vb->va", t[:, :, :3], v_posed) + t[:, :, 3]
    return vertices, chain[:, :3, 3]


def assert_near(actual, expected, atol, what):
    """Fails naming `what`, the worst index, both values and the tolerance."""
    err = np.abs(np.asarray(actual, np.float64) - np.asarray(expected, np.float64))
    worst = np.unravel_index(np.argmax(err), err.shape)
    if err[worst] > atol:
        raise AssertionError(f"{what}: max |diff| {err[worst]:.3g} > {atol:g} at index {worst} "
                             f"(got {actual[worst]}, expected {expected[worst]})")
