"""B7 feed-forward inhibition (thesis eq. 3.26–3.28, 6.26)."""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param
from loomgraph.layer import RowPass

from ._stencil import row_abs_sum


@njit(cache=True, nogil=True)
def ffi_rows(y0, y1, part, p, ffi, inhibit, n_cell, threshold, enabled):
    # Σ |P| in float64: each row summed (_stencil.row_abs_sum), the rows in order.
    scratch = np.empty(p.shape[1], np.float64)
    for y in range(y0, y1):
        part[y, 0] = row_abs_sum(p[y], scratch)


@njit(cache=True, nogil=True)
def ffi_finish(part, p, ffi, inhibit, n_cell, threshold, enabled):
    total = 0.0
    for y in range(part.shape[0] - 1):
        total += part[y, 0]
    ffi[0] = total / n_cell
    inhibit[0] = enabled and ffi[0] > threshold


@njit(cache=True, nogil=True)
def ffi_kernel(p, ffi, inhibit, n_cell, threshold, enabled):
    """The whole frame: the row pass over all rows, then the finish."""
    h = p.shape[0]
    part = np.empty((h + 1, 1), np.float64)
    ffi_rows(0, h, part, p, ffi, inhibit, n_cell, threshold, enabled)
    ffi_finish(part, p, ffi, inhibit, n_cell, threshold, enabled)


class FeedForwardInhibition(Layer):
    """B7 feed-forward inhibition (thesis eq. 3.26–3.28, 6.26).

    ``FFI(t) = Σ |P(t − 1)| / n_cell``: feed the input through a ``delay: 1``
    edge.  When ``FFI > T_FFI`` (10) and the layer is enabled, ``inhibit`` is
    true and suppresses that frame's spike.  Off in the chapter-3 experiments,
    on in chapter 6 and in Yue & Rind.
    """

    name = "feed_forward_inhibition"
    inputs = {"p": Port("frame", "photoreceptor output, one frame delayed")}
    outputs = {"ffi": Port("scalar", "mean absolute luminance change"),
               "inhibit": Port("flag", "suppress this frame's spike")}

    class Params(LayerParams):
        threshold: float = param(10.0, ge=0, doc="T_FFI on the mean absolute change")
        enabled: bool = param(True, doc="switch FFI on or off")

    @staticmethod
    def constants(params, context):
        return (float(context.n_cell), float(params.threshold), bool(params.enabled))

    switch = ("ffi", "enabled")       # the graph edit `ffi: on|off`
    kernel = ffi_kernel
    rows = (RowPass(ffi_rows, finish=ffi_finish),)
    row_partials = 1
