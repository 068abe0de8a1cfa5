"""The compiled loop, the node-by-node interpreter and pure Python agree on every graph."""

import numpy as np
import pytest

import loomgraph
from loomgraph.stimuli import generate

from .conftest import GRAPHS

ALL_GRAPHS = sorted(GRAPHS.glob("*.yaml"))


def every_port(graph):
    return [f"{name}.{port}" for name, node in graph.nodes.items() for port in node.layer.outputs]


def stimulus_for(graph, size):
    kind = next(iter(graph.inputs.values())).kind
    frames = generate("looming", {"approach_frames": 14, "leading_frames": 2}, size=size)
    frames = frames + np.random.default_rng(1).uniform(0, 20, frames.shape).astype(np.float32)
    return np.repeat(frames[..., None], 3, axis=3) if kind == "rgb" else frames


@pytest.mark.parametrize("path", ALL_GRAPHS, ids=lambda p: p.stem)
def test_interpreted_matches_compiled(path):
    graph = loomgraph.load(path)
    frames = stimulus_for(graph, (24, 32))
    probes = every_port(graph)
    compiled = graph.run(frames, fps=30, size=(24, 32), probes=probes, chunk=5)
    stepwise = graph.run(frames, fps=30, size=(24, 32), probes=probes, mode="interpreted")
    for name in probes:
        np.testing.assert_allclose(stepwise.probes[name], compiled.probes[name], rtol=1e-5,
                                   atol=1e-4, err_msg=name)
    assert stepwise.alarm_frame == compiled.alarm_frame


@pytest.mark.parametrize("path", ALL_GRAPHS, ids=lambda p: p.stem)
def test_pure_python_kernels_match_compiled(path):
    graph = loomgraph.load(path)
    frames = stimulus_for(graph, (8, 10))[:8]
    probes = every_port(graph)
    compiled = graph.run(frames, fps=30, size=(8, 10), probes=probes)
    python = graph.run(frames, fps=30, size=(8, 10), probes=probes, mode="python")
    for name in probes:
        np.testing.assert_allclose(python.probes[name], compiled.probes[name], rtol=1e-4,
                                   atol=1e-3, err_msg=name)


def test_chunk_size_does_not_change_the_numbers():
    graph = loomgraph.load(GRAPHS / "tpm.yaml")
    frames = generate("looming", size=(24, 32))
    a = graph.run(frames, fps=30, size=(24, 32), chunk=1)
    b = graph.run(frames, fps=30, size=(24, 32), chunk=1000)
    np.testing.assert_array_equal(a.outputs["nmp"], b.outputs["nmp"])


def test_frames_are_consumed_lazily_from_an_iterator():
    graph = loomgraph.load(GRAPHS / "tpm.yaml")
    pulled = []

    def frames():
        for i in range(40):
            pulled.append(i)
            yield np.full((24, 32), 100.0 + (i % 7), np.float32)

    seen_when_first_chunk_done = []
    graph.run(frames(), fps=30, size=(24, 32), chunk=8,
              on_chunk=lambda rec, t0: seen_when_first_chunk_done.append(len(pulled)))
    assert seen_when_first_chunk_done[0] == 8          # only one chunk was read
    assert len(pulled) == 40


def test_probe_of_an_input_port_sees_the_delayed_value():
    graph = loomgraph.load(GRAPHS / "tpm.yaml")
    frames = generate("looming", size=(24, 32))
    r = graph.run(frames, fps=30, size=(24, 32), probes=["denoise_on.d", "lateral_on.x"])
    d, x = r.probes["denoise_on.d"], r.probes["lateral_on.x"]
    assert np.all(x[0] == 0)
    np.testing.assert_array_equal(x[1:], d[:-1])


def test_native_size_graph_binds_to_the_input(tmp_path):
    text = (GRAPHS / "tpm.yaml").read_text().replace("size: [96, 128]", "size: native")
    graph = loomgraph.loads(text)
    assert graph.size is None
    r = graph.run(generate("looming", size=(30, 40)), fps=30, probes=["on_off.off"])
    assert r.probes["on_off.off"].shape[1:] == (30, 40)
