"""D6 Fu's ON/OFF summation and grouping (Fu et al. 2018)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param

from ._stencil import MEAN9, W8, correlate3x3


@njit(cache=True, nogil=True)
def fu_summation_kernel(on, on_past, off, off_past, s, g, on_now_k, on_past_k, off_now_k,
                        off_past_k, mean9, off_direct_now, w_on, w_off,
                        theta1, theta2, theta3, threshold):
    h, w = on.shape
    spread_on = np.empty((h, w), dtype=np.float32)
    spread_off = np.empty((h, w), dtype=np.float32)
    scratch = np.empty((h, w), dtype=np.float32)
    # each channel's spread: W8 over a mix of the current and the past frame (the kernels
    # are W8 split by the mixing fractions, see FuSummation.constants)
    correlate3x3(on, on_now_k, spread_on)
    correlate3x3(on_past, on_past_k, scratch)
    for y in range(h):
        for x in range(w):
            spread_on[y, x] += scratch[y, x]
    correlate3x3(off, off_now_k, spread_off)
    correlate3x3(off_past, off_past_k, scratch)
    for y in range(h):
        for x in range(w):
            spread_off[y, x] += scratch[y, x]
    for y in range(h):
        for x in range(w):
            s_on = on[y, x] - w_on * spread_on[y, x]
            direct_off = off[y, x] if off_direct_now else off_past[y, x]
            s_off = spread_off[y, x] - w_off * direct_off
            v = theta1 * s_on + theta2 * s_off + theta3 * s_on * s_off
            s[y, x] = v if v >= threshold else np.float32(0.0)
    correlate3x3(s, mean9, g)


def lowpass_fraction(tau_ms: float, dt_ms: float) -> float:
    """Share of the current frame in Fu's first-order low-pass ``dt / (dt + τ)``."""
    return dt_ms / (dt_ms + tau_ms)


class FuSummation(Layer):
    """D6 Fu's S combination and grouping (Fu et al. 2018; MODELS.md D6).

    ``S_on = ON − w_on · (ON(t−1) ⊛ W8)``, ``S_off = (OFF ⊛ W8) − w_off · OFF(t−1)``
    (one-frame delays stand in for Fu's 30/60 ms low-pass taps, a MODELS.md
    [choice]: feed ``on_past`` and ``off_past`` from the ON/OFF node with
    ``delay: 1``); ``S = θ1·S_on + θ2·S_off + θ3·S_on·S_off``, ``θ = (1, 1, 0)``;
    S is kept where ``S ≥ 30``, else 0; then ``G = S ⊛ MEAN9``.
    ``w_on = 0.5``, ``w_off = 1``.

    ``taps: lowpass`` is the authors' C# reading (LGMDs.cs ``Convolve_ST``): both
    channels spread ``W8`` over a first-order low-pass of the current and the last
    frame, ``a·X(t) + (1 − a)·X(t−1)`` with ``a = Δt / (Δt + τ)``, τ = 30 ms on the
    four nearest neighbours and 60 ms on the diagonals.  ``off_inhibition: current``
    is the same code's OFF direct term, ``w_off · OFF(t)`` in place of
    ``w_off · OFF(t−1)``.  docs/fidelity.md records what each changes.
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
        taps: Literal["one_frame", "lowpass"] = param(
            "one_frame", choice=True,
            doc="one_frame: ON spreads ON(t−1), OFF spreads OFF(t) (MODELS.md D6); "
                "lowpass: both spread a low-pass of X(t) and X(t−1) (Fu's LGMDs.cs)")
        tau_near: float = param(30.0, gt=0, unit="ms",
                                doc="low-pass τ of the four nearest neighbours (taps: lowpass)")
        tau_diagonal: float = param(60.0, gt=0, unit="ms",
                                    doc="low-pass τ of the diagonal neighbours (taps: lowpass)")
        off_inhibition: Literal["delayed", "current"] = param(
            "delayed", choice=True,
            doc="OFF direct term w_off·OFF(t−1) (MODELS.md D6) or w_off·OFF(t) (LGMDs.cs)")

    @staticmethod
    def constants(params, context):
        if params.taps == "lowpass":
            near = lowpass_fraction(params.tau_near, context.dt_ms)
            diagonal = lowpass_fraction(params.tau_diagonal, context.dt_ms)
            now = np.array([[diagonal, near, diagonal], [near, 0.0, near],
                            [diagonal, near, diagonal]], dtype=np.float32)
            on_now = off_now = now
        else:
            on_now = np.zeros((3, 3), np.float32)      # ON(t−1) ⊛ W8
            off_now = np.ones((3, 3), np.float32)      # OFF(t) ⊛ W8
        return (W8 * on_now, W8 * (1 - on_now), W8 * off_now, W8 * (1 - off_now), MEAN9,
                params.off_inhibition == "current", np.float32(params.w_on),
                np.float32(params.w_off), np.float32(params.theta1), np.float32(params.theta2),
                np.float32(params.theta3), np.float32(params.threshold))

    kernel = fu_summation_kernel
