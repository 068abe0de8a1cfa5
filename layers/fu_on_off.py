"""A2 Fu's ON/OFF rectification with a residual (Fu et al. 2018)."""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def fu_on_off_kernel(p, on_past, off_past, on, off, c, d):
    h, w = p.shape
    for y in range(h):
        for x in range(w):
            v = p[y, x]
            on[y, x] = (v if v >= c else np.float32(0.0)) + d * on_past[y, x]
            off[y, x] = (-v if v < -c else np.float32(0.0)) + d * off_past[y, x]


class FuOnOff(Layer):
    """A2 ON/OFF rectification with a residual (Fu et al. 2018; MODELS.md A2).

    ``ON(t) = P · [P ≥ c] + d · ON(t−1)`` and ``OFF(t) = |P| · [P < −c] + d · OFF(t−1)``,
    ``c = 0.1``, ``d = 0.1``.  The residuals ``ON(t−1)`` and ``OFF(t−1)`` come
    through recurrent edges: connect ``on_past`` to this node's ``on`` and
    ``off_past`` to its ``off``, each with ``delay: 1``.
    """

    name = "fu_on_off"
    inputs = {"p": Port("frame", "signed luminance change P"),
              "on_past": Port("frame", "ON(t−1): this node's on through delay: 1"),
              "off_past": Port("frame", "OFF(t−1): this node's off through delay: 1")}
    outputs = {"on": Port("frame", "ON channel"), "off": Port("frame", "OFF channel")}

    class Params(LayerParams):
        c: float = param(0.1, ge=0, unit="grey levels", doc="threshold c on |P|")
        d: float = param(0.1, ge=0, le=1, doc="residual fraction d of the previous frame")

    @staticmethod
    def constants(params, context):
        return (np.float32(params.c), np.float32(params.d))

    kernel = fu_on_off_kernel
