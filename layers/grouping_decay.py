"""D5 grouping-and-decay G layer (Yue & Rind 2006)."""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param

from ._stencil import MEAN9, correlate3x3


@njit(cache=True, nogil=True)
def grouping_decay_kernel(s, g, weights, delta_c, c_omega, c_de, t_de):
    h, w = s.shape
    ce = np.empty((h, w), dtype=np.float32)
    correlate3x3(s, weights, ce)
    peak = np.float32(0.0)
    for y in range(h):
        for x in range(w):
            if abs(ce[y, x]) > peak:
                peak = abs(ce[y, x])
    omega = np.float32(delta_c) + peak / np.float32(c_omega)
    for y in range(h):
        for x in range(w):
            v = s[y, x] * ce[y, x] / omega
            g[y, x] = v if v * c_de >= t_de else np.float32(0.0)


class GroupingDecay(Layer):
    """D5 grouping-and-decay G layer (Yue & Rind 2006; MODELS.md D5).

    Grouped excitation ``Ce = S ⊛ MEAN9``; scale ``ω = Δc + max|Ce| / C_ω``;
    ``G = S · Ce / ω``; keep ``G`` where ``G · C_de ≥ T_de``, else 0 (the decay
    removes small, isolated excitation).  ``C_ω = 4``, ``Δc = 0.01``,
    ``C_de = 0.5``, ``T_de = 15``.  It is the G layer of Yue & Rind's model (TCM1)
    and of the initial competition model TPM-G (thesis Fig. 2.8).
    """

    name = "grouping_decay"
    inputs = {"s": Port("frame", "summation S")}
    outputs = {"g": Port("frame", "grouped excitation G")}

    class Params(LayerParams):
        delta_c: float = param(0.01, gt=0, doc="Δc keeping ω away from zero")
        c_omega: float = param(4.0, gt=0, doc="C_ω dividing max|Ce|")
        c_de: float = param(0.5, ge=0, doc="decay coefficient C_de")
        t_de: float = param(15.0, ge=0, doc="decay threshold T_de on G · C_de")

    @staticmethod
    def constants(params, context):
        return (MEAN9, np.float32(params.delta_c), np.float32(params.c_omega),
                np.float32(params.c_de), np.float32(params.t_de))

    kernel = grouping_decay_kernel
