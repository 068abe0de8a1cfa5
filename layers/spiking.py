"""B5 spiking (thesis eq. 3.24), gated by feed-forward inhibition (B7)."""

from __future__ import annotations

from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def spiking_kernel(nmp, inhibit, spike, threshold):
    spike[0] = nmp[0] > threshold and not inhibit[0]


class Spiking(Layer):
    """B5 spiking (thesis eq. 3.24): ``spike(t) = NMP(t) > T_s``.

    ``T_s = 0.7`` for the exponential NMP, 0.8 for Yue & Rind's sigmoid.  When
    the optional ``inhibit`` flag (B7 feed-forward inhibition) is true the
    frame's spike is suppressed.
    """

    name = "spiking"
    inputs = {"nmp": Port("scalar", "normalised membrane potential"),
              "inhibit": Port("flag", "feed-forward inhibition (optional)", optional=True)}
    outputs = {"spike": Port("flag", "a spike this frame")}

    class Params(LayerParams):
        threshold: float = param(0.7, ge=0, le=1, doc="spiking threshold T_s on NMP")

    @staticmethod
    def constants(params, context):
        return (float(params.threshold),)

    @classmethod
    def thresholds(cls, params):
        return {"nmp": params.threshold}

    kernel = spiking_kernel
