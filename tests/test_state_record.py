"""A layer's state record (named, typed fields) reaches its kernel by name on every path:
the compiled loop (serial and pipelined), the step-by-step executor, the kernels' Python
source, and a plain-Python kernel; a run starts again from the record's initial values."""

import numpy as np
from numba import njit

import loomgraph
from loomgraph import Layer, Port, state_record
from loomgraph.compile import compiler
from loomgraph.engine.plan import build_plan
from loomgraph.model.registry import default_registry
from loomgraph.testing import check_layer

from .conftest import REPO
from .test_compiler import unit_cost_pipeline

TALLY = state_record(frames=np.int64, total=np.float64, seen_bright=np.bool_)


@njit(cache=True, nogil=True)
def _tally(x, mean, frames, bright, memory):
    memory.frames += 1
    memory.total += x[0, 0]
    if x[0, 0] > 100.0:
        memory.seen_bright = True
    mean[0] = memory.total / memory.frames
    frames[0] = memory.frames
    bright[0] = memory.seen_bright


def _tally_python(x, mean, frames, bright, memory):
    _tally.py_func(x, mean, frames, bright, memory)


class _Tally(Layer):
    """Running mean of the top-left pixel, the frame count and whether it was ever bright."""

    inputs = {"x": Port("frame")}
    outputs = {"mean": Port("scalar"), "frames": Port("scalar"), "bright": Port("flag")}
    state = ("memory",)

    @classmethod
    def state_shapes(cls, params, context):
        return {"memory": TALLY}


class Tally(_Tally):
    name = "tally_jitted"
    kernel = _tally


class TallyPython(_Tally):
    name = "tally_python"
    kernel = _tally_python        # a plain function, assigned as it is


GRAPH = """loomgraph: 1
name: tally
fps: 30
size: [6, 8]
inputs: {luminance: frame}
nodes:
  gain: {layer: scale, params: {gain: 2.0}, inputs: {x: luminance}}
  t: {layer: LAYER, inputs: {INPUT: gain.y}}
outputs: {out: t.OUTPUT}
"""
PROBES = ["t.mean", "t.frames", "t.bright"]


def _graph(layer):
    registry = default_registry().copy()
    registry.register(layer, "tests")
    text = GRAPH.replace("LAYER", layer.name).replace("INPUT", next(iter(layer.inputs)))
    return loomgraph.loads(text.replace("OUTPUT", next(iter(layer.outputs))), registry=registry)


def _frames():
    frames = np.zeros((9, 6, 8), np.float32)
    frames[:, 0, 0] = [3.5, 10.0, 70.25, 1.0, 0.0, 12.5, 80.0, 7.0, 2.0]
    return frames


def _expected(frames):
    x = 2.0 * frames[:, 0, 0].astype(np.float64)
    count = np.arange(1, len(x) + 1)
    return {"t.mean": np.cumsum(x) / count, "t.frames": count.astype(np.float64),
            "t.bright": np.maximum.accumulate(x > 100.0)}


def _check(probes, expected):
    for name, values in expected.items():
        np.testing.assert_array_equal(probes[name].reshape(-1), values, err_msg=name)


def test_a_state_record_is_read_and_written_by_name_on_every_path():
    check_layer(Tally)
    check_layer(TallyPython)
    frames = _frames()
    expected = _expected(frames)
    graph = _graph(Tally)
    for mode in ("compiled", "interpreted", "python"):
        for _ in range(2):        # a second run starts from the record's zeros again
            _check(graph.run(frames, probes=PROBES, mode=mode).probes, expected)
    plan = build_plan(graph, graph.context(fps=30, size=(6, 8)), {p: p for p in PROBES})
    executor = compiler.compile_plan(plan, strategy=unit_cost_pipeline(plan))
    assert "prange" in executor.source
    out = [executor([frames[:4]], 0), executor([frames[4:]], 4)]
    _check({p: np.concatenate([o[p] for o in out]) for p in PROBES}, expected)
    python = _graph(TallyPython)
    _check(python.run(frames, probes=PROBES, mode="interpreted").probes, expected)


def test_the_readme_example_of_a_state_record_works():
    readme = (REPO / "README.md").read_text()
    start = readme.index("```python", readme.index("A plain Python kernel with a state record"))
    source = readme[start + len("```python"):readme.index("```\n", start + 3)]
    space: dict = {}
    exec(compile(source, "README.md", "exec"), space)
    layer = space["RelativeChange"]
    check_layer(layer)
    result = _graph(layer).run(_frames() + 1.0, probes=["t.ratio"], mode="interpreted")
    assert np.isfinite(result.probes["t.ratio"]).all()


def _spy(name):
    """The plain-Python tally layer, named ``name``, keeping every state record it is given."""
    seen = []

    def spy(x, mean, frames, bright, memory):
        seen.append(memory)
        _tally_python(x, mean, frames, bright, memory)

    return type("Spy", (_Tally,), {"name": name, "kernel": spy}), seen


def test_a_plain_python_kernel_gets_the_fast_view_and_a_numba_kernel_its_record():
    from loomgraph.model.state import RecordView, python_record, record_view
    Spy, seen = _spy("tally_spy")
    _graph(Spy).run(_frames()[:3], mode="interpreted")
    assert all(isinstance(m, RecordView) for m in seen)
    assert type(seen[-1].frames) is np.int64 and seen[-1].frames == 3
    assert type(seen[-1].seen_bright) is np.bool_
    memory = np.zeros(*TALLY)
    fast, slow = python_record(memory), record_view(memory)
    fast.total = 2.5
    slow.frames = 4
    assert (fast.frames, slow.total) == (4, 2.5) and memory["total"] == 2.5
    assert "frames=" in repr(fast)


def test_the_testing_helper_hands_a_plain_kernel_its_record_as_the_executor_does():
    from loomgraph.model.layer import Context
    from loomgraph.model.state import RecordView
    from loomgraph.testing import call_kernel
    Spy, seen = _spy("tally_spy_helper")
    ctx = Context(fps=30.0, height=4, width=5)
    params = Spy.Params()
    state = Spy.initial_state(params, ctx)
    for frame in _frames()[:3]:
        call_kernel(Spy, params, ctx, [frame[:4, :5].astype(np.float32)], state=state)
    assert all(isinstance(m, RecordView) for m in seen)
    assert state["memory"]["frames"] == 3                      # it wrote the state
