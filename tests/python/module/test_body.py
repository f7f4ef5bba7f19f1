"""smplsynth.Body against the independent numpy LBS (tests/python/smpl_reference.py), the
committed float64 reference of the tiny model, and `smplsynth forward`."""

from pathlib import Path

import numpy as np
import pytest
import smplsynth
import torch
from conftest import DATA, DEFAULT_BODY, TINY_MODEL, run_cli
from smpl_reference import NUM_JOINTS, assert_near, lbs, load_model

TOLERANCE = 1e-5  # metres: float32 against the float64 reference
SMPL_JOINT_NAMES = [
    "pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2", "left_ankle",
    "right_ankle", "spine3", "left_foot", "right_foot", "neck", "left_collar", "right_collar", "head",
    "left_shoulder", "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist",
    "left_hand", "right_hand"]


def random_parameters(B, K, seed):
    """betas (B, K) in ±2, pose (B, 72) in ±0.6 rad, transl (B, 3) in ±1 m, float64."""
    rng = np.random.default_rng(seed)
    return (rng.uniform(-2, 2, (B, K)), rng.uniform(-0.6, 0.6, (B, 3 * NUM_JOINTS)),
            rng.uniform(-1, 1, (B, 3)))


def smplx_forward(body, betas, pose, transl=None):
    """Body.forward with smplx's split of the 72-column pose."""
    return body.forward(betas=betas, body_pose=pose[:, 3:], global_orient=pose[:, :3], transl=transl)


def check_against_reference(body, model_path, B, seed):
    model = load_model(model_path)
    betas, pose, transl = random_parameters(B, model["shapedirs"].shape[2], seed)
    out = smplx_forward(body, betas, pose, transl)
    V = model["v_template"].shape[0]
    assert (out.vertices.shape, out.vertices.dtype) == ((B, V, 3), np.float32)
    assert (out.joints.shape, out.joints.dtype) == ((B, NUM_JOINTS, 3), np.float32)
    for b in range(B):
        vertices, joints = lbs(model, betas[b], pose[b])
        assert_near(out.vertices[b], vertices + transl[b], TOLERANCE, f"body {b} vertices")
        assert_near(out.joints[b], joints + transl[b], TOLERANCE, f"body {b} joints")


def test_tiny_model_matches_reference_lbs(tiny_body):
    assert np.abs(load_model(TINY_MODEL)["posedirs"]).max() > 0  # the pose blend is exercised
    check_against_reference(tiny_body, TINY_MODEL, B=7, seed=1)


def test_default_body_matches_reference_lbs(default_body):
    check_against_reference(default_body, DEFAULT_BODY, B=3, seed=2)


def test_matches_committed_float64_reference(tiny_body):
    ref = np.load(DATA / "tiny_forward_ref.npz")
    out = smplx_forward(tiny_body, ref["betas"], ref["pose"], ref["transl"])
    assert_near(out.vertices, ref["vertices"], TOLERANCE, "vertices")
    assert_near(out.joints, ref["joints"], TOLERANCE, "joints")


def test_body_pose_and_global_orient_are_the_commands_pose(tiny_body, tmp_path):
    """smplx's arguments joined are `smplsynth forward`'s 72-column pose: the same bits."""
    ref = np.load(DATA / "tiny_forward_ref.npz")
    run_cli("forward", "--model", TINY_MODEL, "--params", DATA / "tiny_forward_ref.npz",
            "--out", tmp_path / "out.npz", "--quiet")
    cli = np.load(tmp_path / "out.npz")
    out = smplx_forward(tiny_body, ref["betas"], ref["pose"], ref["transl"])
    np.testing.assert_array_equal(out.vertices, cli["vertices"])
    np.testing.assert_array_equal(out.joints, cli["joints"])
    np.testing.assert_array_equal(tiny_body.faces, cli["faces"])


def test_a_batch_of_several_blocks_is_its_bodies_one_at_a_time(tiny_body):
    """600 bodies are posed 256 at a time (Ctrl-C is seen between blocks): each body's bits are
    those of the body alone, and the reference LBS's at the blocks' edges."""
    B = 600
    betas, pose, transl = random_parameters(B, 10, seed=4)
    batch = smplx_forward(tiny_body, betas, pose, transl)
    for b in range(B):
        alone = smplx_forward(tiny_body, betas[b:b + 1], pose[b:b + 1], transl[b:b + 1])
        np.testing.assert_array_equal(batch.vertices[b], alone.vertices[0], err_msg=f"body {b}")
        np.testing.assert_array_equal(batch.joints[b], alone.joints[0], err_msg=f"body {b}")
    model = load_model(TINY_MODEL)
    for b in (0, 255, 256, 511, 512, 599):
        vertices, joints = lbs(model, betas[b], pose[b])
        assert_near(batch.vertices[b], vertices + transl[b], TOLERANCE, f"body {b} vertices")
        assert_near(batch.joints[b], joints + transl[b], TOLERANCE, f"body {b} joints")


def test_inputs_of_any_float_dtype_order_and_torch_tensors_give_the_same_bits(tiny_body):
    betas, pose, transl = random_parameters(5, 10, seed=3)
    f32 = [np.ascontiguousarray(a, np.float32) for a in (betas, pose, transl)]
    want = smplx_forward(tiny_body, *f32)
    variants = {
        "float64": (betas, pose, transl),  # rounded to float32 like the command's npz input
        "fortran": [np.asfortranarray(a) for a in f32],
        "torch": [torch.from_numpy(a) for a in f32],
        "strided": [np.repeat(a, 2, axis=0)[::2] for a in f32],
    }
    for name, (b, p, t) in variants.items():
        got = smplx_forward(tiny_body, b, p, t)
        np.testing.assert_array_equal(got.vertices, want.vertices, err_msg=name)
        np.testing.assert_array_equal(got.joints, want.joints, err_msg=name)


def test_omitted_arguments_are_zeros(tiny_body):
    zero = tiny_body.forward()
    assert zero.vertices.shape == (1, 42, 3)
    explicit = tiny_body.forward(betas=np.zeros((1, 10)), body_pose=np.zeros((1, 69)),
                                 global_orient=np.zeros((1, 3)), transl=np.zeros((1, 3)))
    np.testing.assert_array_equal(zero.vertices, explicit.vertices)
    assert_near(zero.vertices[0], load_model(TINY_MODEL)["v_template"], 1e-6, "rest pose")
    fewer_betas = tiny_body.forward(betas=np.full((2, 3), 0.5))
    padded = np.zeros((2, 10))
    padded[:, :3] = 0.5
    np.testing.assert_array_equal(fewer_betas.vertices, tiny_body.forward(betas=padded).vertices)


def test_model_arrays(tiny_body, default_body):
    model = load_model(TINY_MODEL)
    np.testing.assert_array_equal(tiny_body.faces, model["faces"])
    assert tiny_body.faces.dtype == np.int32
    np.testing.assert_array_equal(tiny_body.parents, model["parents"])
    assert tiny_body.joint_names == SMPL_JOINT_NAMES
    assert (tiny_body.num_betas, tiny_body.vertex_count) == (10, 42)
    assert Path(default_body.source).resolve() == DEFAULT_BODY.resolve()  # the build tree's
    assert (default_body.vertex_count, default_body.faces.shape) == (6890, (13776, 3))
