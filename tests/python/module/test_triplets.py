"""smplsynth.Triplets against what `smplsynth generate` wrote (read back with h5py): the same bits
for every array of every triplet, in this process, after a thread-count change, and through
examples/torch_triplets.py in DataLoader workers."""

import json

import h5py
import numpy as np
import pytest
import smplsynth
import torch
from conftest import DATA, TINY_MODEL, run_cli
from torch_dataset import BatchFaces, collate_triplets, npt_item
from torch_triplets import OnTheFlyTriplets

ROLES = ("identity", "pose", "target")
# The default body, stored shuffled and noisy: every array generate writes.
SHUFFLED = dict(ranges="npt-code:6", identities=4, poses=6, triplets=5, seed=3,
                shuffle_vertices=True, pose_noise=0.01)
# The tiny model (non-zero pose correctives) under the NPT preset: three splits.
NPT_TINY = dict(preset="npt", model=str(TINY_MODEL), triplets=5, seed=9)
# The NPT authors' streams and X-DualNet's published test list (docs/protocols.md).
RELEASED_XDUALNET = dict(preset="npt-released", protocol="x-dualnet", model=str(TINY_MODEL),
                         triplets=2, shard_size=500)


def generate_args(options):
    """smplsynth.Triplets' options as `smplsynth generate` flags."""
    args = []
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if value is True:
            args.append(flag)
        else:
            args += [flag, value]
    return args


class Generated:
    """A dataset made by the command, read back whole with h5py."""

    def __init__(self, root, options):
        run_cli("generate", "--out", root, "--quiet", *generate_args(options))
        self.manifest = json.loads((root / "manifest.json").read_text())
        with h5py.File(root / "dataset.h5", "r") as f:
            self.faces = f["faces"][()]
            self.splits = {split: {role: {name: ds[()] for name, ds in f[split][role].items()}
                                   for role in ROLES}
                           for split in f if split != "faces"}


@pytest.fixture(scope="module")
def shuffled(tmp_path_factory):
    return Generated(tmp_path_factory.mktemp("shuffled"), SHUFFLED)


@pytest.fixture(scope="module")
def npt_tiny(tmp_path_factory):
    return Generated(tmp_path_factory.mktemp("npt"), NPT_TINY)


def assert_item_is_row(item, stored, k, where):
    """item[role][name] is stored[role][name][k] bit for bit, with exactly the stored names."""
    assert sorted(item) == sorted(ROLES), where
    for role in ROLES:
        assert sorted(item[role]) == sorted(stored[role]), f"{where} {role}"
        for name, array in item[role].items():
            want = stored[role][name][k]
            assert (array.dtype, array.shape) == (want.dtype, want.shape), f"{where} {role}/{name}"
            np.testing.assert_array_equal(array, want, err_msg=f"{where} {role}/{name}")


def test_every_item_is_generates_triplet(shuffled):
    triplets = smplsynth.Triplets(**SHUFFLED)
    stored = shuffled.splits["train"]
    assert len(triplets) == 5 and triplets.splits == ["train"]
    for k in range(len(triplets)):
        assert_item_is_row(triplets[k], stored, k, f"train[{k}]")
    assert_item_is_row(triplets[-1], stored, 4, "train[-1]")
    np.testing.assert_array_equal(triplets.faces, shuffled.faces)


def test_every_split_of_a_preset_and_the_plan(npt_tiny):
    for split, stored in npt_tiny.splits.items():
        triplets = smplsynth.Triplets(split=split, **NPT_TINY)
        assert len(triplets) == len(stored["target"]["index"]), split
        for k in (0, 1, len(triplets) - 1):
            assert_item_is_row(triplets[k], stored, k, f"{split}[{k}]")
    assert json.loads(triplets.plan) == npt_tiny.manifest["plan"]
    assert sorted(triplets.splits) == sorted(npt_tiny.splits)


def test_the_authors_streams_and_a_published_list(tmp_path):
    generated = Generated(tmp_path, RELEASED_XDUALNET)
    options = {k: v for k, v in RELEASED_XDUALNET.items() if k != "shard_size"}
    triplets = smplsynth.Triplets(split="test", **options)
    assert len(triplets) == 400 and triplets.splits == ["train", "test"]
    for k in (0, 199, 399):
        assert_item_is_row(triplets[k], generated.splits["test"], k, f"test[{k}]")
    # The list's first line: "id25_54.obj id23_178.obj id25_178.obj".
    assert list(triplets[0]["identity"]["index"]) == [25, 54]
    assert list(triplets[0]["pose"]["index"]) == [23, 178]


def test_thread_count_does_not_change_the_bits(shuffled):
    triplets = smplsynth.Triplets(**SHUFFLED)
    earlier = smplsynth.threads()
    try:
        for threads in (1, 2, 3):
            smplsynth.set_threads(threads)
            assert smplsynth.threads() == threads
            assert_item_is_row(triplets[2], shuffled.splits["train"], 2, f"{threads} threads")
    finally:
        smplsynth.set_threads(earlier)


@pytest.mark.parametrize("workers,start", [(0, None), (2, "fork"), (1, "spawn")])
def test_torch_dataset_in_dataloader_workers(shuffled, workers, start):
    """The example's items are the NPT items of the stored triplets: in this process, in forked
    workers (which inherit this process's Triplets) and in a spawned one (which builds its own
    from the pickled options)."""
    dataset = OnTheFlyTriplets(**SHUFFLED)
    dataset[0]  # this process's Triplets has made an item before the workers start
    loader = torch.utils.data.DataLoader(dataset, batch_size=2, num_workers=workers,
                                         multiprocessing_context=start, collate_fn=collate_triplets)
    stored = shuffled.splits["train"]
    faces = shuffled.faces.astype(np.int64)
    items = [{name: tensor[b].numpy() for name, tensor in batch.items()}
             for batch in loader for b in range(len(batch["faces"]))]
    assert len(items) == 5
    for k, item in enumerate(items):
        want = npt_item(stored["identity"]["vertices"][k], stored["pose"]["vertices"][k],
                        stored["target"]["vertices"][k], stored["identity"]["permutation"][k],
                        faces, shuffle_points=False)
        for name, tensor in want.items():
            np.testing.assert_array_equal(item[name], tensor.numpy(), err_msg=f"{workers} workers, item {k} {name}")


def pin_as_aten_does(tensor, device=None):
    """Tensor.pin_memory without a GPU: new memory of the same strides, then copy_ (what ATen's
    _pin_memory does, with the pinned allocator)."""
    length = 1 + sum((n - 1) * stride for n, stride in zip(tensor.shape, tensor.stride()))
    memory = torch.empty(length, dtype=tensor.dtype).storage()
    return torch.empty(0, dtype=tensor.dtype).set_(memory, 0, tensor.shape, tensor.stride()).copy_(tensor)


@pytest.mark.parametrize("shuffle_points", [False, True])
def test_collate_triplets_batches_as_the_default_collate(shuffle_points, monkeypatch):
    """collate_triplets gives default_collate's values; faces shared by every item (model order)
    are one (F, 3) tensor seen B times, not B copies, which DataLoader's pinning still pins."""
    torch.manual_seed(0)
    dataset = OnTheFlyTriplets(**NPT_TINY, shuffle_points=shuffle_points)
    items = [dataset[k] for k in (0, 3, 1)]
    batch, want = collate_triplets(items), torch.utils.data.default_collate(items)
    assert batch.keys() == want.keys()
    for name in want:
        assert torch.equal(batch[name], want[name]), name
    shared = batch["faces"].stride(0) == 0
    assert shared != shuffle_points  # shuffled items have faces of their own
    if not shared:
        return
    assert batch["faces"].data_ptr() == dataset.faces.data_ptr()
    assert type(batch["faces"] + 1) is torch.Tensor
    monkeypatch.setattr(torch.Tensor, "pin_memory", pin_as_aten_does)
    with pytest.raises(RuntimeError, match="single memory location"):
        pin_as_aten_does(dataset.faces.expand(3, *dataset.faces.shape))  # why BatchFaces pins itself
    pinned = torch.utils.data._utils.pin_memory.pin_memory(batch)
    assert isinstance(pinned["faces"], BatchFaces) and torch.equal(pinned["faces"], want["faces"])


def test_shared_faces_cross_from_forked_workers():
    """Unshuffled batches from 2 forked workers: the faces arrive as one (F, 3) seen B times,
    with the values of B copies."""
    dataset = OnTheFlyTriplets(**NPT_TINY)
    dataset[0]  # this process's Triplets has made an item before the workers fork
    loader = torch.utils.data.DataLoader(dataset, batch_size=2, num_workers=2, collate_fn=collate_triplets)
    batches = list(loader)
    assert [len(batch["faces"]) for batch in batches] == [2, 2, 1]  # 5 triplets
    for k, batch in enumerate(batches):
        faces = batch["faces"]
        assert isinstance(faces, BatchFaces) and (faces.stride(0) == 0 or len(faces) == 1), k
        assert all(torch.equal(faces[b], dataset.faces) for b in range(len(faces)))
        for b in range(len(faces)):
            assert torch.equal(batch["target_vertices"][b], dataset[2 * k + b]["target_vertices"])


def test_the_smal_presets_identities_come_from_smals_data_file_as_generate_takes_them():
    """smal_data= is generate's --smal-data: identity i's betas are row i of toys_betas."""
    import pickle
    data = DATA / "smal_data_py2.pkl"
    with open(data, "rb") as f:
        toys = pickle.load(f, encoding="latin1")["toys_betas"]
    triplets = smplsynth.Triplets(preset="smal", split="test", model="default-animal",
                                  smal_data=str(data), triplets=2)
    assert len(triplets) == 400
    for k in (0, 17, 399):
        identity = triplets[k]["identity"]
        np.testing.assert_array_equal(identity["betas"],
                                      toys[identity["index"][0]].astype(np.float32))
