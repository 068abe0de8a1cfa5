"""Determinism: the same graph on the same input gives bit-identical outputs

* across processes (different hash seeds and Numba thread counts),
* across the compiled loop and the node-by-node interpreter (the compiler inlines the very same
  kernels, and row-band passes combine their per-row partials in row order, so the split into
  bands cannot change a sum), and
* across a sweep run on 1 worker and on 2 workers.

The pure-Python kernels (mode="python") are only required to agree within float tolerance:
NumPy and Python evaluate float32 expressions and exp/log through different code than LLVM
(tests/test_executors.py and test_random_graphs.py check that agreement).
"""

import json
import os
import subprocess
import sys

import numba
import numpy as np
import pytest

import loomgraph
from loomgraph.cli import main
from loomgraph.sweep.metrics import TIMINGS

from ..conftest import GRAPHS, REPO
from ..test_executors import every_port, stimulus_for

RUNNER = """
import sys, numpy as np, loomgraph
from loomgraph.stimuli import generate
out = sys.argv[1]
arrays = {}
for name, size in (("tpm", (240, 320)), ("dlmce", (48, 64)), ("fd_s", (48, 64)),
                   ("yue_rind_2006", (48, 64))):
    graph = loomgraph.load(f"graphs/{name}.yaml")
    frames = generate("noisy_looming", {"k": 20, "approach_frames": 10, "leading_frames": 2},
                      size=size, seed=3)
    kind = next(iter(graph.inputs.values())).kind
    if kind == "rgb":
        frames = np.repeat(frames[..., None], 3, axis=3)
    probes = [f"{n}.{p}" for n, node in graph.nodes.items() for p in node.layer.outputs]
    r = graph.run(frames, fps=30, size=size, probes=probes)
    for p in probes:
        arrays[f"{name}/{p}"] = r.probes[p]
np.savez(out, **arrays)
"""


def test_bit_identical_across_processes(tmp_path):
    files = []
    for i, (hash_seed, threads) in enumerate((("1", "1"), ("12345", "2"))):
        out = tmp_path / f"run{i}.npz"
        env = dict(os.environ, PYTHONHASHSEED=hash_seed, NUMBA_NUM_THREADS=threads)
        proc = subprocess.run([sys.executable, "-c", RUNNER, str(out)], cwd=REPO, env=env,
                              capture_output=True, text=True, timeout=600)
        assert proc.returncode == 0, proc.stderr
        files.append(np.load(out))
    a, b = files
    assert sorted(a.files) == sorted(b.files) and a.files
    for name in a.files:
        assert a[name].dtype == b[name].dtype
        assert a[name].tobytes() == b[name].tobytes(), name


def _compiles(graph):
    return all(isinstance(n.layer.kernel, numba.core.dispatcher.Dispatcher)
               for n in graph.nodes.values())


COMPILED_GRAPHS = [p for p in sorted(GRAPHS.glob("*.yaml")) if _compiles(loomgraph.load(p))]


@pytest.mark.parametrize("path", COMPILED_GRAPHS, ids=lambda p: p.stem)
def test_compiled_and_interpreted_are_bit_identical(path):
    graph = loomgraph.load(path)
    frames = stimulus_for(graph, (24, 32))
    probes = every_port(graph)
    compiled = graph.run(frames, fps=30, size=(24, 32), probes=probes, chunk=7)
    stepwise = graph.run(frames, fps=30, size=(24, 32), probes=probes, mode="interpreted")
    for name in probes:
        assert compiled.probes[name].tobytes() == stepwise.probes[name].tobytes(), name


def test_repeated_runs_in_one_process_are_bit_identical():
    graph = loomgraph.load(GRAPHS / "tpm.yaml")
    frames = stimulus_for(graph, (24, 32))
    probes = every_port(graph)
    a = graph.run(frames, fps=30, size=(24, 32), probes=probes)
    b = graph.run(frames, fps=30, size=(24, 32), probes=probes, chunk=1)
    for name in probes:
        assert a.probes[name].tobytes() == b.probes[name].tobytes(), name


SWEEP = """\
sweep: 1
name: determinism
run: {size: [24, 32], mode: compiled}
models:
  D: {graph: tpm}
  none:
    graph: tpm
    edits: [{remove: denoise_on}, {remove: denoise_off}]
parameters:
  - grid: {}
  - grid: {t_c: [5, 20]}
    models: [D]
datasets:
  noise: {stimulus: noisy_looming, params: {k: [0, 30]}, seeds: [0, 1]}
metrics: [d_r, f_a, alarm_frame, nmp_max]
record: {curves: [nmp], probes: [on_off.on]}
"""


def _comparable(out):
    records = {}
    for path in sorted((out / "results").glob("*.json")):
        record = json.loads(path.read_text())
        metrics = {k: v for k, v in record["metrics"].items()
                   if k not in TIMINGS + ("time",)}
        records[path.stem] = {"metrics": metrics, "curves": record.get("curves"),
                              "probes": record.get("probes")}
    return records


def test_a_sweep_on_1_and_on_2_workers_gives_identical_results(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(SWEEP)
    outs = []
    for workers in (1, 2):
        out = tmp_path / f"w{workers}"
        proc = subprocess.run([sys.executable, "-m", "loomgraph", "sweep", str(sweep), "--out",
                               str(out), "--workers", str(workers), "--quiet"], cwd=REPO,
                              capture_output=True, text=True, timeout=600)
        assert proc.returncode == 0, proc.stderr
        outs.append(_comparable(out))
    one, two = outs
    assert len(one) == 16 and one.keys() == two.keys()
    for task in one:
        # JSON floats round-trip float64 exactly, so equality here is bit-for-bit
        assert one[task] == two[task], task
