"""Running a graph over a stream of frames.

Frames are pulled from an iterator in chunks (``chunk`` frames at a time) and
each chunk is run by an executor, so a long video never sits in memory; only
the recorded outputs and probes grow with its length.
"""

from __future__ import annotations

import itertools
import time
from typing import Any, Callable, Iterable, Mapping

import numpy as np

from .errors import InputError, ParameterError
from .graph import Graph
from .plan import build_plan
from .result import Result

MODES = ("compiled", "interpreted", "python")


def _frame_stream(graph: Graph, frames, size, source_name: str):
    from . import media
    if len(graph.inputs) != 1:
        raise ParameterError(f"graph {graph.name!r} has {len(graph.inputs)} inputs; run() feeds one")
    kind = next(iter(graph.inputs.values())).kind
    if kind not in ("frame", "rgb"):
        raise ParameterError(f"graph {graph.name!r}: its input is of kind {kind!r}; run() feeds "
                             "frame or rgb inputs")
    colour = "grey" if kind == "frame" else "rgb"
    if isinstance(frames, np.ndarray) and frames.ndim not in (3, 4):
        raise InputError(f"{source_name}: an array of frames must be shaped (T, H, W) or "
                         f"(T, H, W, 3); got shape {frames.shape}")
    return media.preprocess(iter(frames), size=size, colour=colour, source_name=source_name)


def run(graph: Graph, frames: Iterable[np.ndarray] | np.ndarray, fps: float | None = None, *,
        size: tuple[int, int] | None = None, probes: Iterable[str] = (),
        params: Mapping[str, Any] | None = None, mode: str = "compiled", chunk: int = 256,
        progress: bool = False, total: int | None = None, source: str | None = None,
        on_chunk: Callable[[dict[str, np.ndarray], int], None] | None = None) -> Result:
    """Run ``graph`` over ``frames`` and return a :class:`~loomgraph.result.Result`.

    ``frames``: an array (T, H, W) / (T, H, W, 3), any iterable of frames, or a
    :class:`loomgraph.media.FrameSource` (whose fps is used when ``fps`` is None).
    Frames are converted to grey (or kept in colour for an ``rgb`` input) and
    resized to ``size`` (default: the graph's size) with area interpolation.

    ``probes``: ``node.port`` names to record every frame.  ``params``:
    overrides ``{"node.param": value}``.  ``mode``: ``compiled`` (one Numba loop
    per chunk; the default), ``interpreted`` (a Python loop calling each jitted
    kernel: the debugging path) or ``python`` (the kernels' pure-Python source).
    ``on_chunk(records, t0)`` is called after every chunk (for live alarms).
    """
    if mode not in MODES:
        raise ParameterError(f"mode {mode!r}: choose one of {', '.join(MODES)}")
    if params:
        graph = graph.with_params(params)
    if fps is None:
        fps = getattr(frames, "fps", None) or graph.fps
    if fps <= 0 or not np.isfinite(fps):
        raise ParameterError(f"fps must be a positive number (got {fps})")
    source = source or getattr(frames, "name", None) or "array"
    size = tuple(size) if size else graph.size
    stream = _frame_stream(graph, frames, size, source)
    if size is None:  # a native-size graph: bind to the first frame's size
        first = next(stream)
        size = first.shape[:2]
        stream = itertools.chain([first], stream)
    context = graph.context(fps=fps, size=size)
    if total is None:
        total = getattr(frames, "n_frames", None)
        if total is None and isinstance(frames, np.ndarray):
            total = len(frames)

    probes = list(dict.fromkeys(list(graph.probes) + list(probes)))
    records: dict[str, Any] = {f"out:{k}": ref for k, ref in graph.outputs.items()}
    for name in probes:
        graph.resolve_probe(name)
        records[f"probe:{name}"] = name
    plan = build_plan(graph, context, records)

    from . import compiler, interpreter
    if mode == "compiled" and compiler.can_compile(plan):
        executor = compiler.compile_plan(plan)
    else:
        jit = mode != "python"
        def executor(chunks, t0):
            return interpreter.run_chunk(plan, chunks, t0, jit=jit)

    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=total, unit="frame", desc=graph.name, leave=False)
    pieces: dict[str, list[np.ndarray]] = {name: [] for name in records}
    t0 = 0
    started = time.perf_counter()
    try:
        while True:
            block = list(itertools.islice(stream, chunk))
            if not block:
                break
            arr = np.stack(block)
            out = executor([arr], t0)
            for name, values in out.items():
                pieces[name].append(values)
            if on_chunk is not None:
                on_chunk(out, t0)
            t0 += len(block)
            if bar is not None:
                bar.update(len(block))
    finally:
        if bar is not None:
            bar.close()
    elapsed = time.perf_counter() - started
    if t0 == 0:
        raise InputError(f"{source}: contains no frames")

    def collect(name):
        values = np.concatenate(pieces[name])
        port_shape = values.shape[1:]
        return values.reshape(len(values)) if port_shape == (1,) else values

    outputs = {k: collect(f"out:{k}") for k in graph.outputs}
    probe_values = {k: collect(f"probe:{k}") for k in probes}
    alarm_frame = None
    if "alarm" in outputs:
        hits = np.flatnonzero(outputs["alarm"])
        alarm_frame = int(hits[0]) if hits.size else None
    return Result(graph=graph.name, fps=float(fps), frames=t0, outputs=outputs, probes=probe_values,
                  alarm_frame=alarm_frame, source=source, params=_node_params(graph),
                  thresholds=_thresholds(graph), elapsed_s=elapsed)


def _node_params(graph: Graph) -> dict[str, Any]:
    return {name: node.params.model_dump(mode="json") for name, node in graph.nodes.items()}


def _thresholds(graph: Graph) -> dict[str, float]:
    """Thresholds that layers apply to graph outputs (for plots)."""
    found = {}
    for node in graph.nodes.values():
        for port, value in node.layer.thresholds(node.params).items():
            edge = node.inputs.get(port)
            if edge is None:
                continue
            for out_name, ref in graph.outputs.items():
                if ref == edge.src:
                    found[out_name] = float(value)
    return found
