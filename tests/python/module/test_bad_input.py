"""Bad input raises smplsynth.Error (a ValueError) naming the argument, the shape given and the
shape expected, or the command's message for files and options it refuses; and neither good nor
bad calls leak memory or threads (RSS and the thread count over repeated calls: the sanitizer
build has no Python module, CMakeLists.txt says why)."""

import os

import numpy as np
import pytest
import smplsynth
from conftest import DATA, TINY_MODEL, cli_error

FIXTURES = DATA / "transfer"


def raises(call, *fragments):
    """call() raises smplsynth.Error, a ValueError, whose message holds every fragment."""
    with pytest.raises(ValueError) as raised:
        call()
    assert isinstance(raised.value, smplsynth.Error)
    for fragment in fragments:
        assert fragment in str(raised.value), (fragment, str(raised.value))


def test_forward_shapes(tiny_body):
    ok = np.zeros((2, 69))
    raises(lambda: tiny_body.forward(body_pose=np.zeros((2, 70))), "body_pose", "(B, 69)", "(2, 70)")
    raises(lambda: tiny_body.forward(body_pose=np.zeros(69)), "body_pose", "(B, 69)", "(69,)")
    raises(lambda: tiny_body.forward(body_pose=ok, global_orient=np.zeros((3, 3))),
           "global_orient", "(B=2, 3)", "(3, 3)")
    raises(lambda: tiny_body.forward(body_pose=ok, transl=np.zeros((2, 4))), "transl", "(2, 4)")
    raises(lambda: tiny_body.forward(betas=np.zeros((2, 11))), "betas", "at most 10", "(2, 11)")
    raises(lambda: tiny_body.forward(betas=[["a"]]), "betas", "expected an array of numbers")


def test_forward_non_finite(tiny_body):
    pose = np.zeros((2, 69))
    pose[1, 5] = np.nan
    raises(lambda: tiny_body.forward(body_pose=pose), "body_pose", "[1, 5]", "nan", "finite")
    raises(lambda: tiny_body.forward(transl=np.array([[0, np.inf, 0]])), "transl", "[0, 1]", "inf")


def test_model_files_the_command_refuses(tmp_path):
    arrays = dict(np.load(TINY_MODEL))
    arrays["posedirs"] = arrays["posedirs"][:, :, :200]
    np.savez(tmp_path / "wrong_posedirs.npz", **arrays)
    (tmp_path / "junk.pkl").write_bytes(b"\x80\x02junk")
    for path in (tmp_path / "wrong_posedirs.npz", tmp_path / "junk.pkl", tmp_path / "missing.npz"):
        message = cli_error("model", "info", path)
        with pytest.raises(smplsynth.Error) as raised:
            smplsynth.Body(path)
        assert str(raised.value) == message
    assert "posedirs" in cli_error("model", "info", tmp_path / "wrong_posedirs.npz")


def test_ranges_arguments():
    table = smplsynth.RangeTable("npt-code")
    raises(lambda: table.clamp(np.zeros((3, 71))), "pose", "(N, 72)", "(3, 71)")
    raises(lambda: table.clamp(np.full(72, np.inf)), "pose", "[0]", "inf")
    raises(lambda: table.sample(0), "n", "at least 1")


def test_triplets_options_and_indices(tmp_path):
    raises(lambda: smplsynth.Triplets(identities=0), "identities")
    raises(lambda: smplsynth.Triplets(preset="nptt"), "preset", "npt")
    raises(lambda: smplsynth.Triplets(ranges="npt-code:x"), "ranges[0]", "COUNT")
    raises(lambda: smplsynth.Triplets(split="test"), "test", "train")
    raises(lambda: smplsynth.Triplets(model=tmp_path / "missing.npz"), "missing.npz")
    triplets = smplsynth.Triplets(model=TINY_MODEL, identities=3, poses=4, triplets=2)
    with pytest.raises(IndexError, match="out of range"):
        triplets[2]
    with pytest.raises(IndexError, match="triplet -3 out of range"):  # as given, not -1
        triplets[-3]
    with pytest.raises(TypeError):
        __import__("pickle").dumps(triplets)


@pytest.mark.parametrize("option", ["identities", "poses", "triplets"])
def test_counts_below_one_are_refused_naming_the_keyword(option):
    """-1 is the plan request's "default": a negative count had silently become generate's."""
    for count in (-1, -5, 0):
        with pytest.raises(smplsynth.Error) as raised:
            smplsynth.Triplets(**{option: count})
        assert str(raised.value) == f"{option}: expected a positive integer, got {count}"


def test_plan_errors_name_the_keywords_of_the_call():
    """Too many triplets for generate's default shard size, or for a split: the message names
    `triplets` (which the call has), not shard_size or splits[0].triplets (which it has not)."""
    for triplets in (2_000_000_000, 3_000_000_000):
        with pytest.raises(smplsynth.Error) as raised:
            smplsynth.Triplets(triplets=triplets)
        message = str(raised.value)
        assert message.startswith("triplets: ") and "shard_size" not in message and "splits[" not in message, message
    assert str(raised.value) == "triplets: expected 1 to 2^31, got 3000000000"


def test_out_of_memory_names_the_call():
    """B from a (B, 0) betas array (no memory): 10^15 bodies cannot be held in any address space.
    A bare MemoryError('std::bad_alloc') had named nothing."""
    B = 10**15
    with pytest.raises(smplsynth.OutOfMemory) as raised:
        smplsynth.Body(TINY_MODEL).forward(betas=np.zeros((B, 0), np.float32))
    assert isinstance(raised.value, MemoryError)
    assert str(raised.value) == f"Body.forward: out of memory while posing {B} bodies"
    with pytest.raises(smplsynth.OutOfMemory, match=f"^RangeTable.sample: out of memory while drawing {B} bodies$"):
        smplsynth.RangeTable("npt-code").sample(B)


def test_file_names_that_are_not_utf8_stay_readable(tmp_path):
    """A file name's bytes that are not UTF-8 arrive as \\xNN, where the message had been empty."""
    folder = os.fsencode(tmp_path)
    missing = os.fsdecode(folder + b"/missing\xff.npz")
    for call in (lambda: smplsynth.Body(missing), lambda: smplsynth.Triplets(model=missing)):
        with pytest.raises(smplsynth.Error) as raised:
            call()
        assert str(raised.value) == f"{tmp_path}/missing\\xff.npz: no such file"
    broken = folder + b"/broken\xff.toml"
    open(broken, "wb").write(b"[x\n")
    with pytest.raises(smplsynth.Error) as raised:
        smplsynth.RangeTable(os.fsdecode(broken))
    assert str(raised.value).startswith(f"{tmp_path}/broken\\xff.toml:1:")
    findings = smplsynth.validate_table(os.fsdecode(broken))["findings"]
    assert findings[0]["where"].startswith(f"{tmp_path}/broken\\xff.toml:1:"), findings
    assert findings[0]["text"].startswith(findings[0]["where"]), findings


def test_transfer_and_pmd_arguments():
    network = smplsynth.Transfer(FIXTURES / "small_original.zip.pt")
    mesh = np.zeros((30, 3), np.float32)
    raises(lambda: network.run(mesh, np.zeros((31, 3))), "30", "31")
    raises(lambda: network.run(mesh, np.zeros((2, 30, 3))), "pose", "(30, 3)", "(2, 30, 3)")
    raises(lambda: network.run(np.zeros((30, 4)), mesh), "identity", "(V, 3)", "(30, 4)")
    bad = mesh.copy()
    bad[7, 2] = np.nan
    raises(lambda: network.run(bad, mesh), "identity", "[7, 2]", "nan")
    raises(lambda: smplsynth.pmd(mesh, np.zeros((29, 3))), "target", "(30, 3)", "(29, 3)")


def process_status(field):
    """A field of /proc/self/status as an integer (VmRSS in kB, Threads)."""
    for line in open("/proc/self/status"):
        if line.startswith(field + ":"):
            return int(line.split()[1])
    raise AssertionError(field)


def test_repeated_calls_keep_memory_and_threads(default_body):
    """Hundreds of good and bad calls: RSS stays within 8 MB, no thread is left behind. Each round
    returns about 1 MB of arrays (a forward pass of 8 default bodies, a triplet, a transfer of
    2 × 3000 vertices), so an array that is never freed would show as 300 MB."""
    table = smplsynth.RangeTable("npt-code")
    network = smplsynth.Transfer(FIXTURES / "small_original.zip.pt")
    triplets = smplsynth.Triplets(triplets=2)
    pose = np.zeros((8, 69))
    nan_pose = pose.copy()
    nan_pose[3, 3] = np.nan
    mesh = np.random.default_rng(0).uniform(-1, 1, (2, 3000, 3)).astype(np.float32)

    def round_of_calls():
        default_body.forward(body_pose=pose, betas=np.ones((8, 10)))
        table.sample(8, seed=1)
        table.clamp(np.ones((8, 72)))
        triplets[1]
        network.run(mesh, mesh)
        smplsynth.pmd(mesh, mesh)
        for bad in (lambda: default_body.forward(body_pose=nan_pose),
                    lambda: default_body.forward(body_pose=np.zeros((8, 70))),
                    lambda: network.run(mesh[0], mesh),
                    lambda: smplsynth.Body(TINY_MODEL.with_name("missing.npz")),
                    lambda: triplets[5]):
            with pytest.raises((ValueError, IndexError)):
                bad()

    for _ in range(20):  # warm-up: the OpenMP team, the allocators' pools
        round_of_calls()
    rss, threads = process_status("VmRSS"), process_status("Threads")
    for _ in range(300):
        round_of_calls()
    assert process_status("Threads") == threads
    assert process_status("VmRSS") - rss < 8 * 1024, "RSS grew by more than 8 MB over 300 rounds"
