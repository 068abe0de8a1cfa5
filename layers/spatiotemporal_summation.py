"""A4 spatio-temporal summation, the DLMCE S layer (thesis eq. 5.13–5.16, 6.13–6.16)."""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param

from ._stencil import RING8, correlate3x3


@njit(cache=True, nogil=True)
def spatiotemporal_summation_kernel(e, e_past, i_past, s, fired, weights, threshold):
    correlate3x3(e_past, weights, s)               # E_N(t − k) = E(t − k) ⊛ RING8 (5.13–5.14)
    h, w = e.shape
    for y in range(h):
        for x in range(w):
            v = e[y, x] + s[y, x] - i_past[y, x]   # S_k (5.15)
            s[y, x] = v
            fired[y, x] = 1.0 if v > threshold else 0.0   # Ŝ_k (5.16)


class SpatiotemporalSummation(Layer):
    """A4 spatio-temporal summation, the DLMCE S layer (thesis eq. 5.13–5.16, 6.13–6.16).

    ``S_k(t) = E(t) + (E(t−k) ⊛ RING8) − I(t−k)``; the cell fires,
    ``Ŝ_k = 1``, where ``S_k > T_s`` (0.35), else 0.  The delay k is not in
    the layer: feed ``e_past`` and ``i_past`` through edges with ``delay: k``
    (the DLMCE graph has three of these nodes, k = 1, 2, 3).
    """

    name = "spatiotemporal_summation"
    inputs = {"e": Port("frame", "excitation E(t)"),
              "e_past": Port("frame", "neighbouring excitation source E(t − k) (delay edge k)"),
              "i_past": Port("frame", "self-inhibition I(t − k) (delay edge k)")}
    outputs = {"s": Port("frame", "summation S_k"),
               "fired": Port("frame", "Ŝ_k: 1 where S_k > T_s, else 0")}

    class Params(LayerParams):
        threshold: float = param(0.35, doc="firing threshold T_s (5.16, Table 5.1)")

    @staticmethod
    def constants(params, context):
        return (RING8, np.float32(params.threshold))

    kernel = spatiotemporal_summation_kernel
