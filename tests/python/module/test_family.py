"""smplx-style calls of smplsynth.Body on a model with SMPL-X's layout (hands as PCA coefficients
and as axis-angles, expression, jaw and eyes) against the independent numpy LBS
(tests/python/smpl_reference.py), with smplx's full pose assembled here; and `smplsynth forward`
given the same arguments in its P.npz."""

import numpy as np
import pytest
import smplsynth
from conftest import TINY_MODEL, run_cli
from smpl_reference import assert_near, lbs, load_model

TOLERANCE = 1e-5  # metres: float32 against the float64 reference
# SMPL-X's kinematic tree (smplx's SMPLX, 55 joints), typed in.
SMPLX_PARENTS = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 15, 15,
                 15, 20, 25, 26, 20, 28, 29, 20, 31, 32, 20, 34, 35, 20, 37, 38, 21, 40, 41, 21, 43,
                 44, 21, 46, 47, 21, 49, 50, 21, 52, 53]


def write_smplx_model(path, V=300, seed=0):
    """A random float32 model with SMPL-X's tree, shapedirs of 400 columns (300 shape, then 100
    expression), pose correctives and both hands' PCA, written as the official npz keys."""
    rng = np.random.default_rng(seed)
    J = len(SMPLX_PARENTS)
    weights = np.zeros((V, J))
    regressor = np.zeros((J, V))
    for v in range(V):
        weights[v, rng.choice(J, 4, replace=False)] = rng.uniform(0.1, 1, 4)
    for j in range(J):
        regressor[j, rng.choice(V, 6, replace=False)] = 1 / 6
    arrays = dict(
        v_template=rng.uniform(-0.85, 0.85, (V, 3)),
        shapedirs=rng.normal(0, 0.01, (V, 3, 400)),
        posedirs=rng.normal(0, 0.001, (V, 3, 9 * (J - 1))),
        J_regressor=regressor,
        weights=weights / weights.sum(axis=1, keepdims=True),
        hands_componentsl=np.linalg.qr(rng.normal(size=(45, 45)))[0].T * 0.8,
        hands_componentsr=np.linalg.qr(rng.normal(size=(45, 45)))[0].T * 1.2,
        hands_meanl=rng.normal(0, 0.15, 45),
        hands_meanr=rng.normal(0, 0.15, 45))
    arrays = {k: a.astype(np.float32) for k, a in arrays.items()}
    kintree = np.array([SMPLX_PARENTS, range(J)], dtype=np.int64)
    kintree[0, 0] = 2**32 - 1
    faces = (np.arange(2 * V - 4)[:, None] // 2 + np.arange(3)) % V
    np.savez(path, kintree_table=kintree.astype(np.uint32), f=faces.astype(np.uint32), **arrays)
    return arrays


@pytest.fixture(scope="module")
def smplx_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("smplx") / "SMPLX_NEUTRAL.npz"
    return path, write_smplx_model(path)


def smplx_arguments(B, seed, pca_comps=6):
    """smplx's forward arguments of B bodies: hands as (B, pca_comps) coefficients, float64."""
    rng = np.random.default_rng(seed)
    args = dict(betas=rng.uniform(-1, 1, (B, 10)), expression=rng.uniform(-1, 1, (B, 10)),
                global_orient=rng.uniform(-0.3, 0.3, (B, 3)), body_pose=rng.uniform(-0.3, 0.3, (B, 63)),
                left_hand_pose=rng.uniform(-0.5, 0.5, (B, pca_comps)),
                right_hand_pose=rng.uniform(-0.5, 0.5, (B, pca_comps)), transl=rng.uniform(-1, 1, (B, 3)))
    for part in ("jaw_pose", "leye_pose", "reye_pose"):
        args[part] = rng.uniform(-0.3, 0.3, (B, 3))
    return args


def check_against_reference(out, path, args, hands, b):
    """Body b of `out` against the reference LBS of smplx's full pose, assembled here."""
    coefficients = np.zeros(400)
    coefficients[:args["betas"].shape[1]] = args["betas"][b]
    if "expression" in args:
        coefficients[300:300 + args["expression"].shape[1]] = args["expression"][b]
    pose = np.concatenate([args["global_orient"][b], args["body_pose"][b], args["jaw_pose"][b],
                           args["leye_pose"][b], args["reye_pose"][b], hands[0], hands[1]])
    vertices, joints = lbs(load_model(path), coefficients, pose)
    assert_near(out.vertices[b], vertices + args["transl"][b], TOLERANCE, f"body {b} vertices")
    assert_near(out.joints[b], joints + args["transl"][b], TOLERANCE, f"body {b} joints")


def test_the_model_reads_as_smplx(smplx_file):
    body = smplsynth.Body(smplx_file[0])
    assert (body.family, body.num_betas, body.num_expression_coeffs) == ("smplx", 300, 100)
    assert body.joint_names[22] == "jaw" and body.joint_names[54] == "right_thumb3"
    assert smplsynth.Body(TINY_MODEL).family == "smpl"


def test_pca_hands_expression_jaw_and_eyes_match_the_reference(smplx_file):
    path, arrays = smplx_file
    args = smplx_arguments(3, seed=1)
    out = smplsynth.Body(path).forward(**args)  # smplx's defaults: use_pca, 6 comps, hand mean
    for b in range(3):
        left = args["left_hand_pose"][b] @ arrays["hands_componentsl"][:6] + arrays["hands_meanl"]
        right = args["right_hand_pose"][b] @ arrays["hands_componentsr"][:6] + arrays["hands_meanr"]
        check_against_reference(out, path, args, (left, right), b)


def test_axis_angle_hands_with_a_flat_mean_match_the_reference(smplx_file):
    path, _ = smplx_file
    args = smplx_arguments(2, seed=2, pca_comps=45)
    del args["expression"]
    out = smplsynth.Body(path).forward(**args, use_pca=False, flat_hand_mean=True)
    for b in range(2):
        check_against_reference(out, path, args, (args["left_hand_pose"][b], args["right_hand_pose"][b]), b)


def test_the_command_takes_the_same_arguments_in_its_params_file(smplx_file, tmp_path):
    path, _ = smplx_file
    args = smplx_arguments(4, seed=3, pca_comps=12)
    out = smplsynth.Body(path).forward(**args, num_pca_comps=12, flat_hand_mean=True)
    np.savez(tmp_path / "p.npz", num_pca_comps=12, flat_hand_mean=True, **args)
    run_cli("forward", "--model", path, "--params", tmp_path / "p.npz", "--out", tmp_path / "o.npz", "--quiet")
    cli = np.load(tmp_path / "o.npz")
    np.testing.assert_array_equal(out.vertices, cli["vertices"])
    np.testing.assert_array_equal(out.joints, cli["joints"])


def test_wrong_arguments_are_refused_naming_them(smplx_file, tiny_body):
    body = smplsynth.Body(smplx_file[0])
    with pytest.raises(smplsynth.Error, match=r"left_hand_pose: expected shape \(B, 6\), got \(2, 45\)"):
        body.forward(left_hand_pose=np.zeros((2, 45)))
    with pytest.raises(smplsynth.Error, match=r"body_pose: expected shape \(B, 63\), got \(1, 69\)"):
        body.forward(body_pose=np.zeros((1, 69)))
    with pytest.raises(smplsynth.Error, match="expression: expected .* at most 100"):
        body.forward(expression=np.zeros((1, 101)))
    with pytest.raises(smplsynth.Error, match="jaw_pose: unknown SMPL argument 'jaw_pose'"):
        tiny_body.forward(jaw_pose=np.zeros((1, 3)))
    with pytest.raises(TypeError, match="unexpected keyword argument 'hand_poses'"):
        body.forward(hand_poses=np.zeros((1, 45)))
