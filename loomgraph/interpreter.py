"""The step-by-step executor: a Python loop over frames and nodes.

It is the debugging path.  Each kernel is called from Python, so a breakpoint
or a print between nodes works, and with ``jit=False`` the kernels' pure
Python source (``kernel.py_func``) runs instead of the compiled code.  It moves
exactly the data the compiled executor moves (see :mod:`loomgraph.plan`), so
the two give the same numbers; a test checks this on every graph.
"""

from __future__ import annotations

import numpy as np

from .plan import Plan, bind_arg, buffer_view


def run_chunk(plan: Plan, chunks: list[np.ndarray], t0: int, *, jit: bool = True,
              out=None) -> dict[str, np.ndarray]:
    """Run ``len(chunks[0])`` frames; returns the recorded values of this chunk (in
    ``out``, name → array of the chunk's length, when given)."""
    n = len(chunks[0]) if chunks else 0
    heads = plan.heads
    records = out if out is not None else {
        name: np.empty((n,) + buf.shape, dtype=buf.data.dtype)
        for name, (buf, _) in plan.records.items()}
    kernels = [c.kernel if (jit or not hasattr(c.kernel, "py_func")) else c.kernel.py_func
               for c in plan.calls]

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
        for call, kernel in zip(plan.calls, kernels):
            kernel(*[bind_arg(arg, view=view, t=t) for arg in call.args])
            for buf in call.outputs:
                if buf.mirrored:
                    h = heads[buf.index]
                    buf.data[h + buf.depth] = buf.data[h]
        for name, (buf, delay) in plan.records.items():
            records[name][i] = buf.data[buf.slot(heads[buf.index], delay)]
    return records
