"""The compiled executor: the whole schedule as one Numba loop over frames.

In the manner of Brian2's standalone mode, the plan is turned into Python
source for one ``@njit`` function that loops over a chunk of frames and runs
every step in order, with the ring-buffer heads as local integers; no Python
runs between frames.  Layers with a row form are fused into loops over bands
of rows (:mod:`loomgraph.fusion`); on large frames the generated function is
compiled with ``parallel=True`` and the bands of each loop run on all cores
(``prange``).  Results do not depend on the band split, so the parallel and
the serial function give the same numbers bit for bit.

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
from pathlib import Path

import numba
import numpy as np

from . import fusion
from .plan import Plan

_LOADED: dict[str, object] = {}
_LOCK = threading.Lock()

# Frames of at least this many pixels use the parallel loop (when fused loops exist).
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
    """Builds the argument list and the body of ``run_chunk``."""

    def __init__(self, plan: Plan, parallel: bool):
        self.plan = plan
        self.parallel = parallel
        self.arg_names: list[str] = []
        self.arg_values: list[object] = []
        self.call_args: list[list[str]] = []
        for ci, call in enumerate(plan.calls):
            parts = []
            for ai, arg in enumerate(call.args):
                if arg.kind == "buf":
                    parts.append(self.index(arg.buffer, arg.delay, arg.window))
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

    @staticmethod
    def slot(buf, delay: int) -> str:
        if not buf.ring:
            return "0"
        if buf.mirrored:
            return f"h{buf.index}" if not delay else f"h{buf.index} + {delay}"
        return f"h{buf.index}" if not delay else f"s{buf.index}_{delay}"

    def index(self, buf, delay: int, window: int | None) -> str:
        start = self.slot(buf, delay)
        if window is None:
            return f"b{buf.index}[{start}]"
        return f"b{buf.index}[{start}:{start} + {window}]"

    def delayed_slots(self) -> set[tuple[int, int]]:
        """(buffer, delay) pairs of plain rings read with a delay: one local per frame."""
        found = set()
        for call in self.plan.calls:
            for arg in call.args:
                if arg.kind == "buf" and arg.delay and arg.buffer.ring and not arg.buffer.mirrored:
                    found.add((arg.buffer.index, arg.delay))
        for buf, delay in self.plan.records.values():
            if delay and buf.ring and not buf.mirrored:
                found.add((buf.index, delay))
        return found

    def mirror_whole(self, bufs, indent: str) -> list[str]:
        return [f"{indent}copy_frame(b{b.index}[h{b.index}], b{b.index}[h{b.index} + {b.depth}])"
                for b in bufs if b.mirrored]

    def kernel_lines(self, ci: int, indent: str) -> list[str]:
        call = self.plan.calls[ci]
        lines = [f"{indent}# {call.node}", f"{indent}K{ci}({', '.join(self.call_args[ci])})"]
        return lines + self.mirror_whole(call.outputs, indent)

    def group_lines(self, group: fusion.Group, indent: str) -> list[str]:
        loop = "prange" if self.parallel else "range"
        names = ", ".join(self.plan.calls[c].node for c, _ in group.passes)
        lines = [f"{indent}# rows: {names}",
                 f"{indent}for band in {loop}(nb):",
                 f"{indent}    y0 = (band * height) // nb",
                 f"{indent}    y1 = ((band + 1) * height) // nb"]
        for ci, k in group.passes:
            call = self.plan.calls[ci]
            lines.append(f"{indent}    R{ci}_{k}(y0, y1, p{ci}, {', '.join(self.call_args[ci])})")
            if k == len(call.rows) - 1:
                for b in fusion.row_outputs(call):
                    if b.mirrored:
                        lines.append(f"{indent}    copy_rows(b{b.index}[h{b.index}], "
                                     f"b{b.index}[h{b.index} + {b.depth}], y0, y1)")
        for ci, k in group.finishes:
            call = self.plan.calls[ci]
            lines.append(f"{indent}F{ci}_{k}(p{ci}, {', '.join(self.call_args[ci])})")
            if k == len(call.rows) - 1:
                rows = {b.index for b in fusion.row_outputs(call)}
                lines += self.mirror_whole([b for b in call.outputs if b.index not in rows], indent)
        return lines

    def build(self, steps) -> str:
        plan = self.plan
        inputs = [f"x{i}" for i in range(len(plan.inputs))]
        buffers = [f"b{b.index}" for b in plan.buffers]
        records = [f"r{i}" for i in range(len(plan.records))]
        signature = ", ".join(["n", "t0", "heads", "height", "nb"] + inputs + buffers +
                              self.arg_names + records)
        rings = [b for b in plan.buffers if b.ring]
        body = [f"def run_chunk({signature}):"]
        body += [f"    h{b.index} = heads[{b.index}]" for b in rings]
        body.append("    for i in range(n):")
        body.append("        t = t0 + i")
        for b in rings:
            body.append(f"        h{b.index} = h{b.index} - 1 if h{b.index} > 0 else {b.depth - 1}")
        for bi, delay in sorted(self.delayed_slots()):
            depth = plan.buffers[bi].depth
            body.append(f"        s{bi}_{delay} = h{bi} + {delay} - "
                        f"({depth} if h{bi} + {delay} >= {depth} else 0)")
        for i, b in enumerate(plan.inputs):
            body.append(f"        copy_frame(x{i}[i], b{b.index}[{self.slot(b, 0)}])")
            body += self.mirror_whole([b], "        ")
        for step in steps:
            if isinstance(step, fusion.Kernel):
                body += self.kernel_lines(step.call, "        ")
            else:
                body += self.group_lines(step, "        ")
        for i, (name, (buf, delay)) in enumerate(plan.records.items()):
            body.append(f"        copy_frame({self.index(buf, delay, None)}, r{i}[i])  # {name}")
        body += [f"    heads[{b.index}] = h{b.index}" for b in rings]

        header = ["# Generated by loomgraph.compiler; do not edit.",
                  f"# graph: {plan.graph.name} ({plan.graph.file})",
                  "from numba import njit, prange",
                  "from loomgraph.fusion import copy_frame, copy_rows", ""]
        for ci, c in enumerate(plan.calls):
            header.append(f"K{ci} = None  # {c.node}: set by the loader")
            for k in range(len(c.rows)):
                header.append(f"R{ci}_{k} = None")
                if c.rows[k].finish is not None:
                    header.append(f"F{ci}_{k} = None")
        flags = "cache=True, nogil=True" + (", parallel=True" if self.parallel else "")
        return "\n".join(header + ["", "", f"@njit({flags})"] + body) + "\n"


def generate_source(plan: Plan, *, fuse: bool = True, parallel: bool = False):
    """Source of ``run_chunk``, the names and values of its extra arguments, and the steps."""
    steps = fusion.plan_steps(plan, fuse=fuse)
    src = _Source(plan, parallel)
    return src.build(steps), src.arg_names, src.arg_values, steps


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
                 bands: int | None = None):
    """Return a callable ``f(chunks, t0) -> records`` running the plan's compiled loop.

    ``fuse``: use the layers' row forms (False: whole-frame kernels only).
    ``parallel``: run the fused loops' bands on all cores; None decides by the
    frame size (at least ``PARALLEL_MIN_PIXELS``).  ``bands``: split each frame
    into this many bands of rows (default: :func:`band_count`); the numbers do
    not depend on it.
    """
    steps = fusion.plan_steps(plan, fuse=fuse)
    has_groups = any(isinstance(s, fusion.Group) for s in steps)
    height, width = plan.context.height, plan.context.width
    if parallel is None:
        parallel = has_groups and height * width >= PARALLEL_MIN_PIXELS and \
            numba.config.NUMBA_NUM_THREADS > 1
    parallel = bool(parallel and has_groups)
    if parallel:
        threading_layer()
    src = _Source(plan, parallel)
    source = src.build(steps)
    module = _load_module(source, _functions(plan))
    func = module.run_chunk
    nb = band_count(height, width, parallel) if bands is None else max(1, min(int(bands), height))
    fixed = [*[b.data for b in plan.buffers], *src.arg_values]

    def run_chunk(chunks: list[np.ndarray], t0: int) -> dict[str, np.ndarray]:
        n = len(chunks[0])
        records = {name: np.empty((n,) + buf.shape, dtype=buf.data.dtype)
                   for name, (buf, _) in plan.records.items()}
        func(n, t0, plan.heads, height, nb, *chunks, *fixed, *records.values())
        return records

    run_chunk.source = source
    run_chunk.steps = steps
    run_chunk.parallel = parallel
    run_chunk.bands = nb
    return run_chunk
