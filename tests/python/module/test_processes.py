"""The module across processes and signals, each case in a python of its own under a hard timeout
(so that a hang fails the test instead of stopping CI): a forked child after a parallel call in
its parent (multiprocessing, DataLoader workers) computes what the parent does, and Ctrl-C ends
a long call promptly."""

import json
import os
import signal
import subprocess
import sys

import pytest
from conftest import REPO

PREAMBLE = f"""
import sys
sys.path[:0] = [{str(REPO / "examples")!r}]
import numpy as np, smplsynth
"""


def run_python(script, timeout):
    """The JSON that `script` (after PREAMBLE) prints last; fails if it runs past `timeout` s,
    killing it and every process it forked."""
    process = subprocess.Popen([sys.executable, "-c", PREAMBLE + script], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        out, err = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        out, err = process.communicate()
        pytest.fail(f"still running after {timeout} s (a hang):\n{out}\n{err}")
    assert process.returncode == 0, f"exited {process.returncode}:\n{out}\n{err}"
    return json.loads(out.splitlines()[-1])


FORKED_CHILD = """
import json, multiprocessing
smplsynth.set_threads(2)  # a team of 2 whatever the cores
body = smplsynth.Body()
pose = np.random.default_rng(0).normal(0, 0.3, (64, 69)).astype(np.float32)
parent = body.forward(body_pose=pose).vertices  # a parallel call: this thread's OpenMP team waits

def child(queue):
    first = body.forward(body_pose=pose).vertices
    smplsynth.set_threads(1)
    queue.put((first, body.forward(body_pose=pose).vertices))

fork = multiprocessing.get_context("fork")
queue = fork.Queue()
worker = fork.Process(target=child, args=(queue,))
worker.start()
on_two, on_one = queue.get()
worker.join()
print(json.dumps({"two threads": bool(np.array_equal(on_two, parent)),
                  "one thread": bool(np.array_equal(on_one, parent)),
                  "parent after": bool(np.array_equal(body.forward(body_pose=pose).vertices, parent)),
                  "exit": worker.exitcode}))
"""


def test_a_forked_child_after_a_parallel_call_computes_the_parents_bits():
    """The child inherits the parent's Body and thread count (2): its first call had waited for
    ever on the parent's OpenMP threads, which fork does not copy."""
    assert run_python(FORKED_CHILD, timeout=60) == {
        "two threads": True, "one thread": True, "parent after": True, "exit": 0}


FORKED_DATALOADER = """
import json, torch
from torch_dataset import collate_triplets
from torch_triplets import OnTheFlyTriplets
smplsynth.set_threads(2)  # after torch's import, which sets 1 on some machines
dataset = OnTheFlyTriplets(identities=4, poses=6, triplets=6, seed=5, shuffle_vertices=True)
want = [dataset[k] for k in range(len(dataset))]  # parallel calls in this thread before the fork
loader = torch.utils.data.DataLoader(  # Linux's default start method: fork
    dataset, batch_size=2, num_workers=2, collate_fn=collate_triplets,
    worker_init_fn=lambda worker: smplsynth.set_threads(2))  # torch sets 1; more works too
got = [{name: tensor[b] for name, tensor in batch.items()}
       for batch in loader for b in range(len(batch["faces"]))]
print(json.dumps({"items": len(got),
                  "equal": [all(torch.equal(g[name], w[name]) for name in w)
                            for g, w in zip(got, want)]}))
"""


def test_forked_dataloader_workers_make_the_parents_items():
    """examples/torch_triplets.py in 2 forked workers that run 2 threads each, after the parent
    made every item: the same tensors, bit for bit."""
    assert run_python(FORKED_DATALOADER, timeout=120) == {"items": 6, "equal": [True] * 6}


INTERRUPTED_TRANSFER = f"""
import json, os, signal, threading, time
network = smplsynth.Transfer({str(REPO / "tests/data/transfer/small_original.zip.pt")!r})
mesh = np.random.default_rng(0).uniform(-1, 1, (6890, 3)).astype(np.float32)
one = network.run(mesh, mesh)
times = []
for _ in range(5):
    start = time.perf_counter()
    assert np.array_equal(network.run(mesh, mesh), one)
    times.append(time.perf_counter() - start)
pair_seconds = sorted(times)[2]  # the median: a loaded machine's pairs vary tenfold
pairs = max(10, int(10 / pair_seconds) + 1)  # a call of 10 s or more
meshes = np.ascontiguousarray(np.broadcast_to(mesh, (pairs, *mesh.shape)))  # read in place
threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT)).start()
start = time.perf_counter()
try:
    network.run(meshes, meshes)
    outcome = "returned"
except KeyboardInterrupt:
    outcome = "KeyboardInterrupt"
print(json.dumps({{"outcome": outcome, "seconds": time.perf_counter() - start,
                  "call seconds": pairs * pair_seconds,
                  "same after": bool(np.array_equal(network.run(mesh, mesh), one))}}))
"""


def test_ctrl_c_ends_a_long_transfer_within_a_pair():
    """SIGINT 0.5 s into a Transfer.run of 10 s or more raises KeyboardInterrupt within 2 s (it
    had come when the call ended), and the network then runs a pair as before."""
    result = run_python(INTERRUPTED_TRANSFER, timeout=120)
    assert result["outcome"] == "KeyboardInterrupt"
    assert result["call seconds"] >= 10
    assert result["seconds"] < 0.5 + 2, result
    assert result["same after"]
