"""The compiled executor: the whole schedule as one Numba loop over frames.

In the manner of Brian2's standalone mode, the plan is turned into Python
source for one ``@njit`` function that loops over a chunk of frames and runs
every step in order, with the ring-buffer heads as local integers; no Python
runs between frames.  Layers with a row form are fused into loops over bands
of rows (:mod:`loomgraph.fusion`).  On large frames the function is compiled
with ``parallel=True`` in one of the ways of :mod:`loomgraph.parallel` (bands
of rows, a pipeline of stages over frames, or independent frames), each giving
the serial loop's numbers bit for bit.

The source is written to a file in the cache folder (``LOOMGRAPH_CACHE_DIR``,
default ``~/.cache/loomgraph``) named by a hash of the source and of the
kernels' modules, so Numba's on-disk cache (``cache=True``) lets a second
process skip compilation.  The source does not depend on the frame size, so
one compilation serves every size.

Generated code is written here by hand because no library turns a dataflow
schedule into one compiled loop; Numba compiles it.
"""

from __future__ import annotations

import hashlib
import importlib.util
import inspect
import os
import sys
import threading
import time
from pathlib import Path

import numba
import numpy as np

from . import fusion
from . import parallel as parallel_mod
from .plan import Plan

_LOADED: dict[str, object] = {}
_STRATEGIES: dict[tuple, object] = {}
_LOCK = threading.Lock()

# Frames of at least this many pixels may use several cores (see loomgraph.parallel).
PARALLEL_MIN_PIXELS = 160 * 160
# Rows per band aim at about this many pixels, so that a band of every frame in
# a fused loop stays in the core's cache from one pass to the next.
BAND_PIXELS = 16384


def cache_dir() -> Path:
    root = os.environ.get("LOOMGRAPH_CACHE_DIR")
    path = Path(root) if root else Path.home() / ".cache" / "loomgraph"
    path = path / "generated"
    path.mkdir(parents=True, exist_ok=True)
    return path


def can_compile(plan: Plan) -> bool:
    """True if every kernel is a Numba dispatcher."""
    return all(hasattr(c.kernel, "py_func") for c in plan.calls)


def threading_layer() -> str:
    """Pick Numba's threading layer once: OpenMP if available (safe to launch from
    several Python threads), else the workqueue.  ``NUMBA_THREADING_LAYER`` wins."""
    if os.environ.get("NUMBA_THREADING_LAYER"):
        return numba.config.THREADING_LAYER
    if numba.config.THREADING_LAYER == "default":
        try:
            from numba.np.ufunc import omppool  # noqa: F401
            numba.config.THREADING_LAYER = "omp"
        except ImportError:
            numba.config.THREADING_LAYER = "workqueue"
    return numba.config.THREADING_LAYER


def band_count(height: int, width: int, parallel: bool) -> int:
    """How many bands of rows a fused loop splits a frame into."""
    rows = max(1, BAND_PIXELS // max(1, width))
    bands = max(1, -(-height // rows))
    if parallel:
        bands = max(bands, 2 * numba.get_num_threads())
    return min(bands, height)


# --------------------------------------------------------------------------- source


class _Source:
    """Builds the argument list and the body of ``run_chunk`` for one strategy.

    ``kind``: ``serial`` or ``bands`` (one loop over the chunk's frames; ``bands``
    runs the fused row loops' bands with ``prange``), ``pipeline`` (stage j of
    the steps works on frame s − j; ``stages`` gives each step's stage) or
    ``frames`` (the chunk's frames split among ``workers`` buffer sets)."""

    def __init__(self, plan: Plan, steps, kind: str = "serial", stages=None, workers: int = 1,
                 alias_inputs: bool = True):
        self.plan = plan
        self.steps = steps
        self.kind = kind
        self.workers = workers
        self.stages = list(stages) if stages else [0] * len(steps)
        self.stage_of_call = {ci: st for step, st in zip(steps, self.stages)
                              for ci in parallel_mod.step_calls(step)}
        self.producer = {b.index: self.stage_of_call.get(ci, 0)
                         for ci, c in enumerate(plan.calls) for b in c.outputs}
        self.arg_names: list[str] = []
        self.arg_values: list[object] = []
        self.call_args: list[list[str]] = []
        self.slots: set[tuple[int, int]] = set()     # (buffer, offset) of plain rings
        # A one-slot buffer needs no copy in or out: a graph input's slot is the input
        # chunk's frame itself, and a recorded port's slot is its record of this frame.
        self.alias: dict[int, str] = {}
        for i, b in enumerate(plan.inputs):
            if not b.ring and alias_inputs:         # (not for uint8 chunks: they are converted)
                self.alias[b.index] = f"x{i}"
        for k, (buf, delay) in enumerate(plan.records.values()):
            if not delay and not buf.ring and buf.index not in self.alias:
                self.alias[buf.index] = f"r{k}"
        for ci, call in enumerate(plan.calls):
            parts = []
            for ai, arg in enumerate(call.args):
                if arg.kind == "buf":
                    parts.append(self.index(arg.buffer, self.offset(ci, arg), arg.window))
                elif arg.kind == "t":
                    parts.append("t")
                else:
                    name = f"a{ci}_{ai}"
                    self.arg_names.append(name)
                    self.arg_values.append(arg.value)
                    parts.append(name)
            if call.part is not None:
                self.arg_names.append(f"p{ci}")
                self.arg_values.append(call.part)
            self.call_args.append(parts)

    def offset(self, ci: int, arg) -> int:
        """How many slots behind its ring's head call ``ci`` reads ``arg``."""
        gap = self.stage_of_call.get(ci, 0) - self.producer.get(arg.buffer.index, 0)
        return arg.delay + gap

    def buf(self, index: int) -> str:
        return f"b{index}[part]" if self.kind == "frames" else f"b{index}"

    def part(self, ci: int) -> str:
        return f"p{ci}[part]" if self.kind == "frames" else f"p{ci}"

    def slot(self, buf, offset: int) -> str:
        if not buf.ring:
            return "0"
        if buf.mirrored:
            return f"h{buf.index}" if not offset else f"h{buf.index} + {offset}"
        if offset:
            self.slots.add((buf.index, offset))
            return f"s{buf.index}_{offset}"
        return f"h{buf.index}"

    def index(self, buf, offset: int, window: int | None) -> str:
        if buf.index in self.alias:                   # one slot: offset 0, window ≤ 1
            name = self.alias[buf.index]
            return f"{name}[i]" if window is None else f"{name}[i:i + {window}]"
        start = self.slot(buf, offset)
        if window is None:
            return f"{self.buf(buf.index)}[{start}]"
        return f"{self.buf(buf.index)}[{start}:{start} + {window}]"

    def mirror_whole(self, bufs, indent: str) -> list[str]:
        return [f"{indent}copy_frame({self.buf(b.index)}[h{b.index}], "
                f"{self.buf(b.index)}[h{b.index} + {b.depth}])" for b in bufs if b.mirrored]

    def kernel_lines(self, ci: int, indent: str) -> list[str]:
        call = self.plan.calls[ci]
        lines = [f"{indent}# {call.node}", f"{indent}K{ci}({', '.join(self.call_args[ci])})"]
        return lines + self.mirror_whole(call.outputs, indent)

    def group_lines(self, group: fusion.Group, indent: str) -> list[str]:
        loop = "prange" if self.kind == "bands" else "range"
        names = ", ".join(self.plan.calls[c].node for c, _ in group.passes)
        lines = [f"{indent}# rows: {names}",
                 f"{indent}for band in {loop}(nb):",
                 f"{indent}    y0 = (band * height) // nb",
                 f"{indent}    y1 = ((band + 1) * height) // nb"]
        for ci, k in group.passes:
            call = self.plan.calls[ci]
            lines.append(f"{indent}    R{ci}_{k}(y0, y1, {self.part(ci)}, "
                         f"{', '.join(self.call_args[ci])})")
            if k == len(call.rows) - 1:
                for b in fusion.row_outputs(call):
                    if b.mirrored:
                        lines.append(f"{indent}    copy_rows({self.buf(b.index)}[h{b.index}], "
                                     f"{self.buf(b.index)}[h{b.index} + {b.depth}], y0, y1)")
        for ci, k in group.finishes:
            call = self.plan.calls[ci]
            lines.append(f"{indent}F{ci}_{k}({self.part(ci)}, {', '.join(self.call_args[ci])})")
            if k == len(call.rows) - 1:
                rows = {b.index for b in fusion.row_outputs(call)}
                lines += self.mirror_whole([b for b in call.outputs if b.index not in rows], indent)
        return lines

    def frame_lines(self, stage: int | None, indent: str) -> list[str]:
        """Input copy, the steps (of one stage) and the records of frame i."""
        plan = self.plan
        lines = []
        if stage in (None, 0):
            for i, b in enumerate(plan.inputs):
                if b.index in self.alias:
                    continue
                slot = f"{self.buf(b.index)}[{self.slot(b, 0)}]"
                if b.mirrored:
                    lines.append(f"{indent}copy_frame2(x{i}[i], {slot}, "
                                 f"{self.buf(b.index)}[h{b.index} + {b.depth}])")
                else:
                    lines.append(f"{indent}copy_frame(x{i}[i], {slot})")
        for step, st in zip(self.steps, self.stages):
            if stage is not None and st != stage:
                continue
            if isinstance(step, fusion.Kernel):
                lines += self.kernel_lines(step.call, indent)
            else:
                lines += self.group_lines(step, indent)
        for i, (name, (buf, delay)) in enumerate(plan.records.items()):
            if self.alias.get(buf.index) == f"r{i}":
                continue                                  # written in place by its layer
            if stage is None or self.producer.get(buf.index, 0) == stage:
                lines.append(f"{indent}copy_frame({self.index(buf, delay, None)}, r{i}[i])"
                             f"  # {name}")
        return lines

    def head_lines(self, bufs, indent: str) -> list[str]:
        return [f"{indent}h{b.index} = h{b.index} - 1 if h{b.index} > 0 else {b.depth - 1}"
                for b in bufs]

    def slot_lines(self, indent: str) -> list[str]:
        lines = []
        for bi, offset in sorted(self.slots):
            depth = self.plan.buffers[bi].depth
            lines.append(f"{indent}s{bi}_{offset} = h{bi} + {offset} - "
                         f"({depth} if h{bi} + {offset} >= {depth} else 0)")
        return lines

    def build(self) -> str:
        plan = self.plan
        inputs = [f"x{i}" for i in range(len(plan.inputs))]
        buffers = [f"b{b.index}" for b in plan.buffers]
        records = [f"r{i}" for i in range(len(plan.records))]
        signature = ", ".join(["n", "t0", "heads", "height", "nb"] + inputs + buffers +
                              self.arg_names + records)
        rings = [b for b in plan.buffers if b.ring]
        body = [f"def run_chunk({signature}):"]
        body += [f"    h{b.index} = heads[{b.index}]" for b in rings]
        if self.kind in ("serial", "bands"):
            frame = self.frame_lines(None, "        ")     # fills self.slots
            body.append("    for i in range(n):")
            body.append("        t = t0 + i")
            body += self.head_lines(rings, "        ")
            body += self.slot_lines("        ")
            body += frame
        elif self.kind == "frames":
            body.append(f"    for part in prange({self.workers}):")
            body.append(f"        for i in range((part * n) // {self.workers}, "
                        f"((part + 1) * n) // {self.workers}):")
            body.append("            t = t0 + i")
            body += self.frame_lines(None, "            ")
        else:                                                # pipeline
            # Every head moves every step, so that a stage-j ring's head is at frame
            # t0 + step − j throughout (fill and drain included): a reader in stage m
            # then finds frame − d at a fixed offset d + m − j.  Heads start j frames
            # back and end where the serial loop would leave them.
            k = max(self.stages) + 1
            stage_bodies = [self.frame_lines(st, "                ") for st in range(k)]
            for b in rings:
                st = self.producer.get(b.index, 0)
                if st:
                    body.append(f"    h{b.index} = (h{b.index} + {st}) % {b.depth}")
            body.append(f"    for step in range(n + {k - 1}):")
            body += self.head_lines(rings, "        ")
            body += self.slot_lines("        ")
            body.append(f"        for stage in prange({k}):")
            for st in range(k):
                body.append(f"            {'if' if st == 0 else 'elif'} stage == {st}:")
                body.append(f"                i = step - {st}")
                body.append("                if 0 <= i < n:")
                body.append("                    t = t0 + i")
                body += ["    " + line for line in stage_bodies[st]]
            for b in rings:
                back = k - 1 - self.producer.get(b.index, 0)
                if back:
                    body.append(f"    h{b.index} = (h{b.index} + {back}) % {b.depth}")
        body += [f"    heads[{b.index}] = h{b.index}" for b in rings]

        header = ["# Generated by loomgraph.compiler; do not edit.",
                  f"# graph: {plan.graph.name} ({plan.graph.file}); loop: {self.kind}",
                  "from numba import njit, prange",
                  "from loomgraph.fusion import copy_frame, copy_frame2, copy_rows", ""]
        for ci, c in enumerate(plan.calls):
            header.append(f"K{ci} = None  # {c.node}: set by the loader")
            for k in range(len(c.rows)):
                header.append(f"R{ci}_{k} = None")
                if c.rows[k].finish is not None:
                    header.append(f"F{ci}_{k} = None")
        flags = "cache=True, nogil=True" + (", parallel=True" if self.kind != "serial" else "")
        return "\n".join(header + ["", "", f"@njit({flags})"] + body) + "\n"


def generate_source(plan: Plan, *, fuse: bool = True, kind: str = "serial", stages=None,
                    workers: int = 1):
    """Source of ``run_chunk``, the names and values of its extra arguments, and the steps."""
    steps = fusion.plan_steps(plan, fuse=fuse)
    src = _Source(plan, steps, kind, stages, workers)
    return src.build(), src.arg_names, src.arg_values, steps


# --------------------------------------------------------------------------- loading


_FOLDER_HASHES: dict[Path, str] = {}


def _folder_hash(folder: Path) -> str:
    """Hash of every module in a kernel's folder (once per process: Numba's own cache
    does not notice edits to a kernel's callees, so the key covers the whole folder)."""
    digest = _FOLDER_HASHES.get(folder)
    if digest is None:
        h = hashlib.sha256()
        for path in sorted(folder.glob("*.py")):
            h.update(path.name.encode())
            h.update(path.read_bytes())
        digest = _FOLDER_HASHES[folder] = h.hexdigest()
    return digest


_FINGERPRINTS: dict[tuple[str, str], str] = {}


def _kernel_fingerprint(kernel) -> str:
    func = kernel.py_func
    key = (func.__module__, func.__qualname__)
    found = _FINGERPRINTS.get(key)
    if found is None:
        h = hashlib.sha256(f"{func.__module__}.{func.__qualname__}".encode())
        try:
            h.update(_folder_hash(Path(inspect.getfile(func)).parent).encode())
        except (TypeError, OSError):
            h.update(inspect.getsource(func).encode())
        found = _FINGERPRINTS[key] = h.hexdigest()
    return found


def _functions(plan: Plan):
    """Every compiled function the generated module calls, by its global name."""
    found = {}
    for ci, call in enumerate(plan.calls):
        found[f"K{ci}"] = call.kernel
        for k, rp in enumerate(call.rows):
            found[f"R{ci}_{k}"] = rp.kernel
            if rp.finish is not None:
                found[f"F{ci}_{k}"] = rp.finish
    return found


def _fingerprints(functions) -> str:
    digest = hashlib.sha256()
    for func in functions.values():
        digest.update(_kernel_fingerprint(func).encode())
    digest.update(_folder_hash(Path(fusion.__file__).parent).encode())
    return digest.hexdigest()


def _load_module(source: str, functions):
    digest = hashlib.sha256(source.encode())
    digest.update(numba.__version__.encode())
    digest.update(_fingerprints(functions).encode())
    key = digest.hexdigest()[:24]
    with _LOCK:
        module = _LOADED.get(key)
        if module is None:
            path = cache_dir() / f"lg_{key}.py"
            if not path.exists():
                tmp = path.with_suffix(f".{os.getpid()}.{threading.get_ident()}.tmp")
                tmp.write_text(source)
                os.replace(tmp, path)
            spec = importlib.util.spec_from_file_location(f"loomgraph_generated_{key}", path)
            module = importlib.util.module_from_spec(spec)
            sys.modules[spec.name] = module
            spec.loader.exec_module(module)
            for name, func in functions.items():
                setattr(module, name, func)
            _LOADED[key] = module
    return module


def compile_plan(plan: Plan, *, fuse: bool = True, parallel: bool | None = None,
                 bands: int | None = None, strategy: parallel_mod.Strategy | None = None,
                 chunk: int = 16):
    """Return a callable ``f(chunks, t0) -> records`` running the plan's compiled loop.

    ``fuse``: use the layers' row forms (False: whole-frame kernels only).
    ``parallel``: False runs one core; None (the default) uses several cores on
    frames of at least ``PARALLEL_MIN_PIXELS`` when :func:`loomgraph.parallel.choose`
    finds a way that pays; True uses the best parallel way at any size.
    ``strategy`` imposes one (tests).  ``bands``: split each frame into this many
    bands of rows (default: :func:`band_count`).  ``chunk``: the frames per call
    to expect.  None of these changes the numbers.
    """
    steps = fusion.plan_steps(plan, fuse=fuse)
    height, width = plan.context.height, plan.context.width
    threads = numba.config.NUMBA_NUM_THREADS
    if strategy is None:
        if parallel is False or threads < 2 or \
                (parallel is None and height * width < PARALLEL_MIN_PIXELS):
            strategy = parallel_mod.Strategy("serial")
        else:                   # measured once per graph structure, size and chunk
            key = (hashlib.sha256(_Source(plan, steps).build().encode()).hexdigest(),
                   height, width, chunk, threads, parallel)
            strategy = _STRATEGIES.get(key)
            if strategy is None:
                strategy = parallel_mod.choose(plan, steps, chunk=chunk, force=parallel is True)
                _STRATEGIES[key] = strategy
    if strategy.kind != "serial":
        threading_layer()
    if strategy.kind == "pipeline":
        parallel_mod.deepen(plan, parallel_mod.pipeline_depths(plan, steps, strategy.stages))
    loop = _Loop(plan, steps, strategy, bands)
    if strategy.kind == "serial":
        pick = None
    else:
        serial = parallel_mod.Strategy("serial")
        pick = _Adaptive(loop, lambda: _Loop(plan, steps, serial, bands),
                         enabled=parallel is None)

    def run_chunk(chunks: list[np.ndarray], t0: int, out=None) -> dict[str, np.ndarray]:
        """Run the chunk's frames; the records go into ``out`` (name → array of the
        chunk's length, C-contiguous) when given, else into new arrays."""
        alias = all(c.dtype == b.data.dtype for c, b in zip(chunks, plan.inputs))
        if not alias:
            chunks = [c if c.dtype == np.uint8 else c.astype(b.data.dtype)
                      for c, b in zip(chunks, plan.inputs)]
        chunks = [np.ascontiguousarray(c) for c in chunks]
        n = len(chunks[0])
        records = out if out is not None else {
            name: np.empty((n,) + buf.shape, dtype=buf.data.dtype)
            for name, (buf, _) in plan.records.items()}
        args = [*chunks, *[records[name] for name in plan.records]]
        if pick is None:
            loop(n, t0, alias, args)
        else:
            pick(n, t0, alias, args)
        return records

    run_chunk.source = loop.source
    run_chunk.steps = steps
    run_chunk.strategy = strategy
    run_chunk.parallel = strategy.kind != "serial"
    run_chunk.bands = loop.nb
    run_chunk.adaptive = pick
    return run_chunk


class _Loop:
    """One generated loop bound to the plan's arrays (and its uint8-input variant)."""

    def __init__(self, plan: Plan, steps, strategy, bands):
        self.plan, self.steps, self.strategy = plan, steps, strategy
        src = _Source(plan, steps, strategy.kind, strategy.stages, strategy.workers)
        self.source = src.build()
        self.variants = {True: _load_module(self.source, _functions(plan)).run_chunk}
        height, width = plan.context.height, plan.context.width
        self.nb = band_count(height, width, strategy.kind == "bands") if bands is None else \
            max(1, min(int(bands), height))
        buffers = [b.data for b in plan.buffers]
        values = list(src.arg_values)
        if strategy.kind == "frames":            # one set of buffers and scratch per worker
            k = strategy.workers
            buffers = [np.zeros((k,) + b.shape, b.dtype) for b in buffers]
            values = [np.zeros((k,) + v.shape, v.dtype) if name.startswith("p") else v
                      for name, v in zip(src.arg_names, values)]
        self.fixed = [*buffers, *values]

    def function(self, alias: bool):
        """The loop for chunks already of the buffers' dtype (read in place) or not
        (uint8 frames, converted as they are copied into the input buffer)."""
        if alias not in self.variants:
            st = self.strategy
            other = _Source(self.plan, self.steps, st.kind, st.stages, st.workers,
                            alias_inputs=False).build()
            self.variants[alias] = _load_module(other, _functions(self.plan)).run_chunk
        return self.variants[alias]

    def __call__(self, n, t0, alias, args):
        inputs, records = args[:len(self.plan.inputs)], args[len(self.plan.inputs):]
        self.function(alias)(n, t0, self.plan.heads, self.plan.context.height, self.nb,
                             *inputs, *self.fixed, *records)


class _Adaptive:
    """Runs the parallel loop, but now and then times the serial loop against it and
    keeps whichever took less time per frame on the last try: when other work
    occupies the cores, the parallel loop can be slower than one core.  Both loops
    run the same plan, so they may take turns from chunk to chunk.  A loop's first
    call (loading or compiling it) is not timed."""

    RETRY = 16          # calls between two tries of the loop not in use

    def __init__(self, fast: _Loop, make_serial, enabled: bool = True):
        self.loops = {"parallel": fast}
        self.make_serial = make_serial
        self.enabled = enabled
        self.per_frame: dict[str, float] = {}
        self.warm: set[str] = set()
        self.calls = 0
        self.using = "parallel"

    def _choose(self) -> str:
        if not self.enabled:
            return "parallel"
        if "parallel" not in self.per_frame:
            return "parallel"
        if "serial" not in self.per_frame:
            return "serial"
        best = min(self.per_frame, key=self.per_frame.get)
        if self.calls % self.RETRY == 0:
            return "serial" if best == "parallel" else "parallel"
        return best

    def __call__(self, n, t0, alias, args):
        name = self._choose()
        self.calls += 1
        if name not in self.loops:
            self.loops[name] = self.make_serial()
        self.using = name
        start = time.perf_counter()
        self.loops[name](n, t0, alias, args)
        seconds = time.perf_counter() - start
        key = (name, alias)
        if key in self.warm:
            self.per_frame[name] = seconds / max(1, n)
        self.warm.add(key)
