"""smplsynth.RangeTable and validate_table against `smplsynth ranges sample|clamp|validate`."""

import numpy as np
import pytest
import smplsynth
from conftest import REPO, cli_error, run_cli

# One unknown joint (an error, with a suggestion) and one bound beyond ±180° (a warning).
BROKEN_TABLE = """name = "broken"
units = "degrees"
representation = "axis-angle"

[joints.left_elbw]
y = [-60, 0]

[joints.right_knee]
x = [0, 200]
"""
WARNING_TABLE = """name = "wide"
units = "degrees"
representation = "axis-angle"

[joints.right_knee]
x = [0, 200]
"""


def test_sample_is_the_commands_sample(tmp_path):
    table = smplsynth.RangeTable("npt-code")
    betas, pose = table.sample(40, seed=7, stream=3)
    run_cli("ranges", "sample", "--ranges", "npt-code", "--count", 40, "--seed", 7, "--stream", 3,
            "--out", tmp_path / "s.npz", "--quiet")
    cli = np.load(tmp_path / "s.npz")
    assert (betas.dtype, betas.shape, pose.shape) == (np.float32, (40, 10), (40, 72))
    np.testing.assert_array_equal(betas, cli["betas"])
    np.testing.assert_array_equal(pose, cli["pose"])


def test_samples_keep_to_the_bounds_and_clamp_leaves_them(tmp_path):
    table = smplsynth.RangeTable(REPO / "ranges" / "npt-paper.toml")  # a path, not a name
    assert table.name == "npt-paper"
    _, pose = table.sample(200, seed=1)
    lo, hi = table.bounds[..., 0].reshape(-1), table.bounds[..., 1].reshape(-1)
    slack = 1e-6  # radians: float32 rounding of the bounds
    assert ((lo - slack <= pose) & (pose <= hi + slack)).all()
    np.testing.assert_array_equal(table.clamp(pose), pose)


def test_clamp_is_the_commands_clamp(tmp_path):
    rng = np.random.default_rng(4)
    given = rng.uniform(-1.5, 1.5, (30, 72)).astype(np.float32)
    np.savez(tmp_path / "in.npz", pose=given)
    out = run_cli("ranges", "clamp", "--ranges", "npt-code", "--in", tmp_path / "in.npz",
                  "--out", tmp_path / "out.npz")
    clamped, stats = smplsynth.RangeTable("npt-code").clamp(given, return_stats=True)
    np.testing.assert_array_equal(clamped, np.load(tmp_path / "out.npz")["pose"])
    assert not np.array_equal(clamped, given)  # the input is left alone, the copy changed
    assert stats["poses"] == 30 and f"{stats['poses_changed']} changed" in out.stdout
    assert f"{stats['components_changed']} components moved" in out.stdout
    one = smplsynth.RangeTable("npt-code").clamp(given[3])
    np.testing.assert_array_equal(one, clamped[3])


def test_validate_reports_what_the_command_prints(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text(BROKEN_TABLE)
    report = smplsynth.validate_table(path)
    printed = run_cli("ranges", "validate", path, check=False)
    assert printed.returncode == 1
    assert not report["ok"] and report["errors"] >= 1 and report["warnings"] >= 1
    assert [f["text"] for f in report["findings"]] == [
        line for line in printed.stdout.splitlines() if ": error: " in line or ": warning: " in line]
    unknown = next(f for f in report["findings"] if f["severity"] == "error")
    assert "left_elbw" in unknown["message"] and "left_elbow" in unknown["message"]
    assert unknown["where"].startswith(str(path) + ":5:")


def test_validate_strict_and_a_loaded_tables_report(tmp_path):
    path = tmp_path / "wide.toml"
    path.write_text(WARNING_TABLE)
    table = smplsynth.RangeTable(path)  # warnings do not stop loading
    relaxed, strict = table.validate(), table.validate(strict=True)
    assert (relaxed["ok"], strict["ok"], relaxed["errors"]) == (True, False, 0)
    assert relaxed["warnings"] == len(relaxed["findings"]) > 0
    assert all(f["severity"] == "warning" and "right_knee" in f["text"] for f in relaxed["findings"])
    assert relaxed == smplsynth.validate_table(path)
    assert smplsynth.RangeTable("npt-code").validate(strict=True)["ok"]


def test_tables_the_command_refuses_raise_its_message(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text(BROKEN_TABLE)
    for argument in (str(path), "npt-cod", str(tmp_path / "missing.toml")):
        message = cli_error("ranges", "sample", "--ranges", argument, "--count", 1, "--seed", 0,
                            "--out", tmp_path / "x.npz")
        with pytest.raises(smplsynth.Error) as raised:
            smplsynth.RangeTable(argument)
        assert str(raised.value) == message
    assert "did you mean" in str(pytest.raises(ValueError, smplsynth.RangeTable, "npt-cod").value)


def test_a_table_for_the_default_animal_draws_its_33_joints_as_the_command_does(tmp_path):
    table = smplsynth.RangeTable("smal", model="default-animal")
    assert len(table.joints) == 33 and table.joints[25] == "Tail1"
    assert table.bounds.shape == (33, 3, 2)
    betas, pose = table.sample(5, seed=2)
    assert betas.shape == (5, 41) and pose.shape == (5, 99)
    lo, hi = table.bounds[..., 0].reshape(-1), table.bounds[..., 1].reshape(-1)
    assert np.all(pose >= lo.astype(np.float32) - 1e-7) and np.all(pose <= hi.astype(np.float32) + 1e-7)
    out = tmp_path / "s.npz"
    run_cli("ranges", "sample", "--ranges", "smal", "--model", "default-animal", "--count", "5",
            "--seed", "2", "--out", str(out), "--quiet")
    with np.load(out) as drawn:
        np.testing.assert_array_equal(drawn["pose"], pose)
    posed = smplsynth.Body("default-animal").forward(betas=betas, global_orient=pose[:, :3],
                                                     body_pose=pose[:, 3:])
    assert posed.vertices.shape == (5, 3889, 3)
    # The human's table on the animal shares only SMAL's spine names: refused.
    with pytest.raises(smplsynth.Error, match="written for another skeleton"):
        smplsynth.RangeTable("npt-code", model="default-animal")
