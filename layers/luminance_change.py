"""R2 luminance change with persistence (Yue & Rind 2006; Rind & Bramwell 1996)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def luminance_change_kernel(luminance, p_past, p, t, weights, absolute, start):
    h, w = p.shape
    n = min(weights.shape[0], p_past.shape[0])
    for y in range(h):
        for x in range(w):
            change = np.float32(0.0)
            if t >= start:  # L(t − 1) does not exist at the first frame: no change there
                change = luminance[0, y, x] - luminance[1, y, x]
                if absolute:
                    change = abs(change)
            acc = change
            for i in range(n):
                acc += weights[i] * p_past[i, y, x]
            p[y, x] = acc


class LuminanceChange(Layer):
    """R2 luminance change with persistence (Yue & Rind 2006; MODELS.md R2).

    ``P(t) = L(t) − L(t−1) + Σ_{i=1}^{n_p} p_i · P(t−i)``, ``p_i = (1 + e^{μ·i})⁻¹``,
    ``μ = 1``, ``n_p = 1``.  The past outputs ``P(t−1) … P(t−n_p)`` arrive through the
    input ``p_past``: connect it to this node's own ``p`` with ``delay: 1`` (a
    recurrent edge; its window is ``n_p``).  ``n_p = 0`` switches persistence off
    (leave ``p_past`` unconnected).  ``absolute: true`` is Rind & Bramwell's
    four-layer photoreceptor ``|L(t) − L(t−1)|``.  There is no change at the
    first frame (P(0) = 0); ``start: 2`` also drops the first change, as the
    authors' MATLAB ``LGMD.m`` (its loop begins at the third frame).  The same
    code's persistence, two past frames at 0.5 each, is ``n_p: 2, mu: 0``.
    """

    name = "luminance_change"
    inputs = {"luminance": Port("frame", "luminance L on the 0..255 scale", window=2),
              "p_past": Port("frame", "P(t−1) … P(t−n_p): this node's p through delay: 1",
                             window=lambda params, ctx: max(1, params.n_p), optional=True)}
    outputs = {"p": Port("frame", "luminance change P with persistence")}
    uses_frame_index = True

    class Params(LayerParams):
        n_p: int = param(1, ge=0, le=32, unit="frames",
                         doc="number of past P frames that persist (0 switches persistence off)")
        mu: float = param(1.0, ge=0, doc="μ of the persistence weights p_i = 1 / (1 + e^{μ i})")
        absolute: bool = param(False, choice=True,
                               doc="|L(t) − L(t−1)| (Rind & Bramwell) instead of the signed change")
        start: int = param(1, ge=1, le=1_000_000, unit="frames", choice=True,
                           doc="first frame with a change: 1 (MODELS.md R2) or 2 (LGMD.m "
                               "drops the first change)")

    @staticmethod
    def constants(params, context):
        # 1 / (1 + e^{μi}) written as e^{−μi} / (1 + e^{−μi}): the same number, but a large μ
        # underflows to 0 instead of overflowing (fuzzing found μ = 1000)
        weights = np.array([math.exp(-params.mu * i) / (1.0 + math.exp(-params.mu * i))
                            for i in range(1, params.n_p + 1)], dtype=np.float32)
        return (weights, bool(params.absolute), int(params.start))

    kernel = luminance_change_kernel
