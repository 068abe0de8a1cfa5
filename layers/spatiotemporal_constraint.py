"""R4 spatio-temporal constraint, the DLMCE P layer (thesis eq. 5.5–5.11, 6.5–6.11)."""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def spatiotemporal_constraint_kernel(l_o, p_o, t, weights, a, warm_start):
    # l_o: (n_f + 2, H, W), newest first.  L̃(t) uses l_o[0 .. n_f], L̃(t−1) uses l_o[1 .. n_f+1].
    taps = weights.shape[0]
    now = taps
    prev = taps
    if warm_start:  # only frames at or after the clip's first frame take part
        now = min(taps, t + 1)
        prev = min(taps, t)
    norm_now = 0.0
    for k in range(now):
        norm_now += weights[k]
    norm_prev = 0.0
    for k in range(prev):
        norm_prev += weights[k]
    h, w = p_o.shape
    total = 0.0
    for y in range(h):
        for x in range(w):
            acc = 0.0
            for k in range(now):
                acc += weights[k] * l_o[k, y, x]
            filtered = acc / norm_now
            total += filtered
            change = 0.0
            if prev > 0:
                acc = 0.0
                for k in range(prev):
                    acc += weights[k] * l_o[k + 1, y, x]
                change = abs(filtered - acc / norm_prev)
            p_o[y, x] = change                     # P, kept here until the frame mean is known
    threshold = a * total / (h * w)                # T_p(t) = a · mean L̃(t)
    peak = 0.0
    for y in range(h):
        for x in range(w):
            v = p_o[y, x] if p_o[y, x] > threshold else 0.0
            p_o[y, x] = v
            if v > peak:
                peak = v
    for y in range(h):
        for x in range(w):
            p_o[y, x] = p_o[y, x] / peak if peak > 0.0 else 0.0


class SpatiotemporalConstraint(Layer):
    """R4 spatio-temporal constraint, the DLMCE P layer (thesis eq. 5.5–5.11, 6.5–6.11).

    1. temporal low-pass ``L̃(t) = Σ_{k=0}^{n_f} w_k L_o(t−k) / Σ w_k``,
       ``w_k = exp(−k / σ)`` (5.6–5.8), σ in frame intervals [choice];
    2. change ``P(t) = |L̃(t) − L̃(t−1)|`` (5.5);
    3. temporal constraint ``P̂ = P if P > T_p else 0``,
       ``T_p(t) = a · mean(L̃(t))`` (5.9–5.10);
    4. spatial constraint ``P_o = P̂ / max P̂``, 0 where max P̂ = 0 (5.11).

    With ``warm_start`` (default) the low-pass sums only frames of the clip
    (``t − k ≥ 0``, weights renormalised) and ``P(0) = 0``, so the clip's first
    frame is not seen as a jump from black; with ``warm_start: false`` the
    frames before the clip are zeros, as on a delay edge.
    """

    name = "spatiotemporal_constraint"
    inputs = {"l_o": Port("frame", "dark-adapted luminance L_o",
                          window=lambda params, ctx: params.n_f + 2)}
    outputs = {"p_o": Port("frame", "constrained, normalised change P_o ∈ [0, 1]")}
    uses_frame_index = True

    class Params(LayerParams):
        sigma: float = param(4.0, gt=0, unit="frames", choice=True,
                             doc="decay σ of the low-pass weights exp(−k/σ), in frame intervals "
                                 "(5.7, Table 5.1)")
        n_f: int = param(3, ge=0, le=64, unit="frames",
                         doc="low-pass taps beyond the current frame, T' = n_f · τ (5.8)")
        a: float = param(0.2, ge=0, doc="α of the adaptive threshold T_p = α · mean L̃ (5.10)")
        warm_start: bool = param(True, choice=True,
                                 doc="low-pass over the clip's own frames only at its start")

    @staticmethod
    def constants(params, context):
        k = np.arange(params.n_f + 1, dtype=np.float64)
        return (np.exp(-k / params.sigma), float(params.a), bool(params.warm_start))

    kernel = spatiotemporal_constraint_kernel
