"""A3 temporal mean, the DLMCE E/I layer (thesis eq. 5.12, 6.12)."""

from __future__ import annotations

from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def temporal_mean_kernel(p_o, e):
    m, h, w = p_o.shape
    for y in range(h):
        for x in range(w):
            acc = 0.0
            for k in range(m):
                acc += p_o[k, y, x]
            e[y, x] = acc / m


class TemporalMean(Layer):
    """A3 temporal mean, the DLMCE E/I layer (thesis eq. 5.12, 6.12).

    ``E(t) = mean_{k=0}^{m−1} P_o(t−k)``, ``m = 3`` [choice: the thesis'
    integral over a "specific time interval" read as the last m frames];
    the I cells carry the same value (``I = E``).  Frames before the clip
    start are zeros.
    """

    name = "temporal_mean"
    inputs = {"p_o": Port("frame", "P layer output P_o", window="m")}
    outputs = {"e": Port("frame", "excitation E (= inhibition I)")}

    class Params(LayerParams):
        m: int = param(3, ge=1, le=256, unit="frames", choice=True,
                       doc="number of frames averaged (5.12)")

    kernel = temporal_mean_kernel
