"""D6 Fu's ON/OFF summation and grouping (Fu et al. 2018)."""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param

from ._stencil import MEAN9, W8, correlate3x3


@njit(cache=True, nogil=True)
def fu_summation_kernel(on, on_past, off, off_past, s, g, w8, mean9, w_on, w_off,
                        theta1, theta2, theta3, threshold):
    h, w = on.shape
    li_on = np.empty((h, w), dtype=np.float32)
    off_spread = np.empty((h, w), dtype=np.float32)
    correlate3x3(on_past, w8, li_on)
    correlate3x3(off, w8, off_spread)
    for y in range(h):
        for x in range(w):
            s_on = on[y, x] - w_on * li_on[y, x]
            s_off = off_spread[y, x] - w_off * off_past[y, x]
            v = theta1 * s_on + theta2 * s_off + theta3 * s_on * s_off
            s[y, x] = v if v >= threshold else np.float32(0.0)
    correlate3x3(s, mean9, g)


class FuSummation(Layer):
    """D6 Fu's S combination and grouping (Fu et al. 2018; MODELS.md D6).

    ``S_on = ON − w_on · (ON(t−1) ⊛ W8)``, ``S_off = (OFF ⊛ W8) − w_off · OFF(t−1)``
    (one-frame delays stand in for Fu's 30/60 ms low-pass taps, a MODELS.md
    [choice]: feed ``on_past`` and ``off_past`` from the ON/OFF node with
    ``delay: 1``); ``S = θ1·S_on + θ2·S_off + θ3·S_on·S_off``, ``θ = (1, 1, 0)``;
    S is kept where ``S ≥ 30``, else 0; then ``G = S ⊛ MEAN9``.
    ``w_on = 0.5``, ``w_off = 1``.
    """

    name = "fu_summation"
    inputs = {"on": Port("frame", "ON channel"),
              "on_past": Port("frame", "ON(t−1), through delay: 1"),
              "off": Port("frame", "OFF channel"),
              "off_past": Port("frame", "OFF(t−1), through delay: 1")}
    outputs = {"s": Port("frame", "combined, thresholded S"),
               "g": Port("frame", "grouped G = S ⊛ MEAN9")}

    class Params(LayerParams):
        w_on: float = param(0.5, ge=0, doc="inhibition weight w_on of the ON channel")
        w_off: float = param(1.0, ge=0, doc="inhibition weight w_off of the OFF channel")
        theta1: float = param(1.0, doc="θ1, weight of S_on")
        theta2: float = param(1.0, doc="θ2, weight of S_off")
        theta3: float = param(0.0, doc="θ3, weight of S_on · S_off")
        threshold: float = param(30.0, doc="S is kept where S ≥ threshold")

    @staticmethod
    def constants(params, context):
        return (W8, MEAN9, np.float32(params.w_on), np.float32(params.w_off),
                np.float32(params.theta1), np.float32(params.theta2), np.float32(params.theta3),
                np.float32(params.threshold))

    kernel = fu_summation_kernel
