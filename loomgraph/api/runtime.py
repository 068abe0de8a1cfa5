"""Running a graph over a stream of frames.

Frames are pulled from an iterator in chunks (``chunk`` frames at a time) and
each chunk is run by an executor, so a long video never sits in memory; only
the recorded outputs and probes grow with its length.
"""

from __future__ import annotations

import itertools
import signal
import threading
import time
import weakref
from dataclasses import replace
from typing import TYPE_CHECKING, Any, Callable, Iterable, Mapping

import numpy as np

from loomgraph.compile import compiler
from loomgraph.engine import interpreter
from loomgraph.io import media
from loomgraph.io.faults import reached
from loomgraph.engine.budget import RunBudget, out_of_memory
from loomgraph.engine.executor import Executor, RunOptions
from loomgraph.model.errors import InputError, ParameterError
from loomgraph.engine.plan import Plan, build_plan
from loomgraph.model.ports import to_element
from loomgraph.model.rings import memory_limit
from loomgraph.engine.result import Result

if TYPE_CHECKING:
    from loomgraph.model.graph import Graph


# A block of input frames holds at most this many bytes (after conversion to float32),
# but at least MIN_BLOCK frames when the caller's chunk allows, so that the parallel loops
# (a pipeline over frames, frames split among cores) have frames to share.
BLOCK_BYTES = 96 * 2**20
MIN_BLOCK = 8


def _block_stream(graph: Graph, frames, size, source_name: str, chunk: int):
    """Blocks of preprocessed frames, (n, H, W[, 3]), n ≤ ``chunk``: float32, or uint8
    where only the dtype would change (the executors convert as they copy).

    An array (or a source backed by one) is converted a block at a time;
    any other iterable frame by frame, then stacked."""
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
    array = frames if isinstance(frames, np.ndarray) else getattr(frames, "array", None)
    if isinstance(array, np.ndarray) and array.ndim in (3, 4):
        out_shape = tuple(size) if size else array.shape[1:3]
        channels = 3 if colour == "rgb" else 1
        per_frame = max(1, int(np.prod(out_shape)) * channels * 4)
        block = _block_frames(chunk, per_frame)
        return media.preprocess_blocks(array, size=size, colour=colour, source_name=source_name,
                                       block=block, keep_uint8=True)
    stream = media.preprocess(iter(frames), size=size, colour=colour, source_name=source_name)
    return _stacked(stream, chunk)


def _block_frames(chunk: int, frame_bytes: int) -> int:
    """Frames per block: up to BLOCK_BYTES (or an eighth of a memory limit set lower), but
    MIN_BLOCK (or, for frames so large that MIN_BLOCK of them pass 4 · that, two; one under
    a tight limit) when ``chunk`` allows."""
    frame_bytes = max(1, int(frame_bytes))
    cap = min(BLOCK_BYTES, memory_limit() // 8)
    least = MIN_BLOCK if MIN_BLOCK * frame_bytes <= 4 * cap else \
        2 if 2 * frame_bytes <= 4 * cap or cap == BLOCK_BYTES else 1
    return max(1, min(chunk, max(least, cap // frame_bytes)))


def _stacked(stream, chunk: int):
    """Stack frames from ``stream`` into blocks of at most ``chunk`` frames (and BLOCK_BYTES).

    The frames are copied into one block array that is reused for every block (the
    executor is done with a block before the next is read): keeping a list of small
    frames alive between the large per-frame temporaries of decoding and resizing
    fragments the heap, and made a 1080p video's resident memory grow by about
    3 MB per frame of a block."""
    first = next(stream, None)
    if first is None:
        return
    block = np.empty((_block_frames(chunk, first.nbytes),) + first.shape, first.dtype)
    block[0] = first
    n = 1
    while True:
        if n == len(block):      # yield before reading on: live frames are not held back
            yield block
            n = 0
        frame = next(stream, None)
        if frame is None:
            break
        block[n] = frame
        n += 1
    if n:
        yield block[:n]


def run(graph: Graph, frames: Iterable[np.ndarray] | np.ndarray, fps: float | None = None, *,
        size: tuple[int, int] | None = None, probes: Iterable[str] = (),
        params: Mapping[str, Any] | None = None, mode: str = "compiled", chunk: int = 256,
        progress: bool = False, total: int | None = None, source: str | None = None,
        on_chunk: Callable[[dict[str, np.ndarray], int], None] | None = None,
        fuse: bool = True, parallel: bool | None = None, stop_on_interrupt: bool = False) -> Result:
    """Run ``graph`` over ``frames`` and return a :class:`~loomgraph.engine.result.Result`.

    ``frames``: an array (T, H, W) / (T, H, W, 3), any iterable of frames, or a
    :class:`loomgraph.io.media.FrameSource` (whose fps is used when ``fps`` is None).
    Frames are converted to grey (or kept in colour for an ``rgb`` input) and
    resized to ``size`` (default: the graph's size) with area interpolation.
    The options are those of :class:`~loomgraph.engine.executor.RunOptions`, made into one
    record here and passed down to the executor.

    Frames are read ``chunk`` at a time (also bounded so that a block of input frames stays
    under ``BLOCK_BYTES``); 1 for live input.  With ``stop_on_interrupt``, the first Ctrl-C
    (SIGINT) stops the run after the chunk in hand and returns the result so far, with
    ``result.interrupted`` set; a second Ctrl-C interrupts at once.  The memory the run
    holds is checked before any frame is read, and again, with the executor's own buffers,
    before the first chunk runs; from then on the plan is frozen.
    """
    options = RunOptions(fps=fps, size=size, probes=probes, params=params, mode=mode, chunk=chunk,
                         progress=progress, total=total, source=source, on_chunk=on_chunk,
                         fuse=fuse, parallel=parallel, stop_on_interrupt=stop_on_interrupt)
    if options.params:
        graph = graph.with_params(options.params)
    if fps is None:
        fps = getattr(frames, "fps", None) or graph.fps
    if fps <= 0 or not np.isfinite(fps):
        raise ParameterError(f"fps must be a positive number (got {fps})")
    source = options.source or getattr(frames, "name", None) or "array"
    size = tuple(options.size) if options.size else graph.size
    chunk = options.chunk
    # a [u8] input gets whole levels (a graph without one input fails in _block_stream)
    element = next((port.dtype for port in graph.inputs.values()), np.float32)
    total = options.total
    if total is None:
        total = getattr(frames, "n_frames", None)
        if total is None and isinstance(frames, np.ndarray):
            total = len(frames)
    array = frames if isinstance(frames, np.ndarray) else getattr(frames, "array", None)
    exact = len(array) if isinstance(array, np.ndarray) else None   # a length to rely on

    probes, records = _records(graph, options.probes)
    try:
        # the memory a run will hold is checked before any frame is read, at the size the
        # graph is bound to (for a native-size graph, the input's when known without reading)
        raw_shape = _raw_frame_shape(frames)
        bound = size or (raw_shape[:2] if raw_shape else None)
        budget = None
        if bound is not None:
            budget = _budget(graph, fps, bound, records, chunk, raw_shape, exact or total)
            budget.check(exact or total, exact=bool(exact))
        stream = (to_element(block, element)
                  for block in _block_stream(graph, frames, size, source, chunk))
        first = next(stream, None)
        if first is None:
            raise InputError(f"{source}: contains no frames")
        if size is None:  # a native-size graph: bind to the first frame's size
            size = first.shape[1:3]
        if budget is None or tuple(bound) != tuple(size):
            budget = _budget(graph, fps, size, records, chunk, raw_shape, exact or total)
            budget.check(exact or total, exact=bool(exact))
        stream = itertools.chain([first], stream)
        context = graph.context(fps=fps, size=size)
        key = (float(fps), tuple(size), tuple(records.items()), options.mode,
               bool(options.fuse), options.parallel, chunk)
        plan, executor = _acquire(graph, key, context, records, options, len(first))
        try:
            if plan.nbytes > budget.rings:    # a pipelined loop's deeper rings: check again
                budget = replace(budget, rings=plan.nbytes)
                budget.check(exact or total, exact=bool(exact))
            plan.freeze()
            return _run(graph, plan, executor, stream, records, probes, options, fps, source,
                        total, exact, budget)
        finally:
            _release(graph, key, plan, executor)
    except MemoryError as exc:      # the last resort: an allocation the budget did not foresee
        raise out_of_memory(source, exc) from None


def _records(graph: Graph, probes: Iterable[str]) -> tuple[list[str], dict[str, Any]]:
    """The probes to record (the graph's and ``probes``) and every record: name → what."""
    probes = list(dict.fromkeys(list(graph.probes) + list(probes)))
    records: dict[str, Any] = {f"out:{k}": ref for k, ref in graph.outputs.items()}
    for name in probes:
        graph.resolve_probe(name)
        records[f"probe:{name}"] = name
    return probes, records


def check_memory(graph: Graph, size: tuple[int, int], fps: float | None = None, *,
                 probes: Iterable[str] = (), chunk: int = 256) -> None:
    """Raise ResourceError if running ``graph`` at ``size`` would pass the memory limit even
    with the least it can hold (its ring buffers and a one-frame block, no outputs kept):
    for the command line to call before it opens (or renders) the input.  :func:`run`
    checks again, with the input's length."""
    _, records = _records(graph, probes)
    _budget(graph, fps or graph.fps, size, records, max(1, int(chunk)), None, 1).check(
        None, exact=False)


def memory_needed(graph: Graph, size: tuple[int, int], frames: int, fps: float | None = None,
                  *, probes: Iterable[str] = (), input_shape: tuple[int, ...] | None = None,
                  chunk: int = 256) -> int:
    """The bytes :func:`run` counts against the memory limit for ``frames`` frames of
    ``input_shape`` (one raw frame; default: a frame of ``size``) at ``size``: what grows
    with the frame size, not the interpreter and libraries a process starts with."""
    _, records = _records(graph, probes)
    budget = _budget(graph, fps or graph.fps, size, records, max(1, int(chunk)), input_shape,
                     frames)
    return budget.fixed + budget.records(frames, exact=True)


def _raw_frame_shape(frames) -> tuple[int, ...] | None:
    """One raw frame's shape, when the input tells it without a frame being read."""
    array = frames if isinstance(frames, np.ndarray) else getattr(frames, "array", None)
    if isinstance(array, np.ndarray) and array.ndim in (3, 4):
        return tuple(int(s) for s in array.shape[1:])
    shape = getattr(frames, "frame_shape", None)
    return tuple(shape) if shape else None


def _budget(graph: Graph, fps: float, size, records, chunk: int, raw_shape,
            frames: int | None) -> RunBudget:
    """The memory budget of running ``graph`` at ``size`` (see :mod:`loomgraph.engine.budget`);
    a block holds at most ``frames`` frames, when that is known."""
    channels = 3 if [p.kind for p in graph.inputs.values()] == ["rgb"] else 1
    frame_bytes = int(size[0]) * int(size[1]) * channels * 4
    block = _block_frames(min(chunk, frames) if frames else chunk, frame_bytes)
    return RunBudget.for_run(graph, graph.context(fps=fps, size=size), records,
                             block_frames=block, channels=channels, input_shape=raw_shape)


# Bound plans and their executors are kept per graph object for the next run on the same
# frame size, so that running a graph many times on short clips does not rebuild them.
_POOL_LOCK = threading.Lock()
_POOLS: dict[int, dict] = {}    # id(graph) -> {key: [(plan, executor), ...]}; see _pool()
POOL_MAX_BYTES = 512 * 2**20    # only plans whose buffers are smaller than this are kept
POOL_PER_KEY = 2


def _pool(graph: Graph) -> dict:
    """The idle plans of one graph object (dropped when the graph is garbage-collected)."""
    pool = _POOLS.get(id(graph))
    if pool is None:
        pool = _POOLS[id(graph)] = {}
        weakref.finalize(graph, _POOLS.pop, id(graph), None)
    return pool


def _acquire(graph: Graph, key, context, records, options: RunOptions,
             chunk: int) -> tuple[Plan, Executor]:
    with _POOL_LOCK:
        idle = _pool(graph).get(key)
        if idle:
            plan, executor = idle.pop()
            plan.reset()
            return plan, executor
    plan = build_plan(graph, context, records)
    if options.mode == "compiled" and compiler.can_compile(plan):
        executor = compiler.compile_plan(plan, fuse=options.fuse, parallel=options.parallel,
                                         chunk=chunk)
    else:
        executor = interpreter.Interpreter(plan, jit=options.mode != "python")
    return plan, executor


def _release(graph: Graph, key, plan: Plan, executor: Executor) -> None:
    if plan.nbytes > POOL_MAX_BYTES:
        return
    with _POOL_LOCK:
        idle = _pool(graph).setdefault(key, [])
        if len(idle) < POOL_PER_KEY:
            idle.append((plan, executor))


def _run(graph: Graph, plan: Plan, executor: Executor, stream, records, probes,
         options: RunOptions, fps: float, source: str, total: int | None, exact: int | None,
         budget: RunBudget) -> Result:
    on_chunk = options.on_chunk
    bar = None
    if options.progress:
        from tqdm import tqdm
        bar = tqdm(total=total, unit="frame", desc=graph.name, leave=False)
    # With a known length the records go straight into the result arrays; otherwise
    # each chunk's records are kept and joined at the end.
    whole = None
    if exact:
        whole = {name: np.empty((exact,) + buf.shape, buf.data.dtype)
                 for name, (buf, _) in plan.records.items()}
    pieces: dict[str, list[np.ndarray]] = {name: [] for name in records}
    t0 = 0
    started = time.perf_counter()
    with _Interrupt(options.stop_on_interrupt) as interrupt:
        try:
            for block in stream:
                n = len(block)
                if whole is not None and t0 + n > exact:    # longer than announced
                    for name, values in whole.items():
                        pieces[name].append(values[:t0])
                    whole = None
                if whole is None:
                    budget.check_growth(t0 + n)   # before this block's records are made
                if whole is not None:
                    out = executor([block], t0, {k: v[t0:t0 + n] for k, v in whole.items()})
                else:
                    out = executor([block], t0)
                    for name, values in out.items():
                        pieces[name].append(values)
                t0 += n
                reached(f"frames {t0}")           # a test's stop point (loomgraph.io.faults)
                if bar is not None:
                    bar.update(len(block))
                if on_chunk is not None:
                    on_chunk(out, t0 - len(block))
                if interrupt.requested:
                    break
        finally:
            if bar is not None:
                bar.close()
    interrupted = interrupt.requested
    elapsed = time.perf_counter() - started
    if t0 == 0:
        raise InputError(f"{source}: contains no frames")

    def collect(name):
        # the chunks of a record are dropped as soon as they are joined (RunBudget.records)
        values = whole[name][:t0] if whole is not None else np.concatenate(pieces.pop(name))
        port_shape = values.shape[1:]
        return values.reshape(len(values)) if port_shape == (1,) else values

    outputs = {k: collect(f"out:{k}") for k in graph.outputs}
    probe_values = {k: collect(f"probe:{k}") for k in probes}
    alarm_frame = None
    alarm = graph.roles.get("alarm")
    if alarm is not None:
        hits = np.flatnonzero(outputs[alarm])
        alarm_frame = int(hits[0]) if hits.size else None
    return Result(graph=graph.name, fps=float(fps), frames=t0, outputs=outputs,
                  probes=probe_values, alarm_frame=alarm_frame, source=source,
                  params=_node_params(graph), thresholds=output_thresholds(graph), elapsed_s=elapsed,
                  roles=dict(graph.roles), interrupted=interrupted, frames_expected=total,
                  parallel=bool(getattr(executor, "parallel", False)),
                  units={k: graph.port(ref).unit for k, ref in graph.outputs.items()
                         if graph.port(ref).unit})


class _Interrupt:
    """With ``enabled``, the first Ctrl-C asks the run to stop after the current chunk
    (``requested``); a second one interrupts at once.  Only in the main thread."""

    def __init__(self, enabled: bool):
        self.enabled = enabled and threading.current_thread() is threading.main_thread()
        self.requested = False
        self._previous = None

    def _handler(self, signum, frame):
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True

    def __enter__(self):
        if self.enabled:
            self._previous = signal.signal(signal.SIGINT, self._handler)
        return self

    def __exit__(self, *exc):
        if self.enabled:
            signal.signal(signal.SIGINT, self._previous)
        return False


def _node_params(graph: Graph) -> dict[str, Any]:
    return {name: node.params.model_dump(mode="json") for name, node in graph.nodes.items()}


def output_thresholds(graph: Graph) -> dict[str, float]:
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
