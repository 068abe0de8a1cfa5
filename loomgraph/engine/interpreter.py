"""The step-by-step executor: a Python loop over frames and nodes.

It is the debugging path.  Each kernel is called from Python, so a breakpoint
or a print between nodes works, and with ``jit=False`` the layers' pure
Python source runs instead of the compiled code: ``kernel.py_func``, or for a
layer with a row form (whose kernel runs its row passes over all rows) the
passes' ``py_func`` over all rows, so a breakpoint in a pass stops.  It moves
exactly the data the compiled executor moves (see :mod:`loomgraph.engine.plan`), so
the two give the same numbers; a test checks this on every graph.
"""

from __future__ import annotations

import numpy as np

from .plan import Plan, bind_arg, buffer_view


class Interpreter:
    """The step-by-step executor of ``plan`` (an :class:`~loomgraph.engine.executor.Executor`):
    the jitted kernels, or with ``jit=False`` their Python source."""

    parallel = False

    def __init__(self, plan: Plan, *, jit: bool = True):
        self.plan, self.jit = plan, jit

    def __call__(self, chunks: list[np.ndarray], t0: int, out=None) -> dict[str, np.ndarray]:
        return run_chunk(self.plan, chunks, t0, jit=self.jit, out=out)


def run_chunk(plan: Plan, chunks: list[np.ndarray], t0: int, *, jit: bool = True,
              out=None) -> dict[str, np.ndarray]:
    """Run ``len(chunks[0])`` frames; returns the recorded values of this chunk (in
    ``out``, name → array of the chunk's length, when given)."""
    n = len(chunks[0]) if chunks else 0
    heads = plan.heads
    records = out if out is not None else {
        name: np.empty((n,) + buf.shape, dtype=buf.data.dtype)
        for name, (buf, _) in plan.records.items()}
    kernels = [c.kernel if jit else python_kernel(c, plan.context.height) for c in plan.calls]
    plain = [not hasattr(k, "py_func") for k in kernels]     # not Numba dispatchers

    def view(arg):
        return buffer_view(arg, heads)

    for i in range(n):
        t = t0 + i
        for buf in plan.buffers:
            if buf.ring:
                heads[buf.index] = (heads[buf.index] - 1) % buf.depth
        for buf, chunk in zip(plan.inputs, chunks):
            h = heads[buf.index]
            buf.data[h] = chunk[i]
            if buf.mirrored:
                buf.data[h + buf.depth] = buf.data[h]
        for call, kernel, python in zip(plan.calls, kernels, plain):
            kernel(*[bind_arg(arg, view=view, t=t, python=python) for arg in call.args])
            for buf in call.outputs:
                if buf.mirrored:
                    h = heads[buf.index]
                    buf.data[h + buf.depth] = buf.data[h]
        for name, (buf, delay) in plan.records.items():
            records[name][i] = buf.data[buf.slot(heads[buf.index], delay)]
    return records


def python_kernel(call, height: int):
    """The pure-Python form of a call's kernel: its row passes' ``py_func`` over rows
    0..height (then each finish) for a layer with a row form, else ``kernel.py_func``
    (the kernel itself when it is plain Python)."""
    if not call.rows:
        return getattr(call.kernel, "py_func", call.kernel)
    passes = [(rp.kernel.py_func, rp.finish.py_func if rp.finish is not None else None)
              for rp in call.rows]
    part = call.part

    def run_rows(*args):
        for rows, finish in passes:
            rows(0, height, part, *args)
            if finish is not None:
                finish(part, *args)
    return run_rows
