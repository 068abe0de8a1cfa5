"""Per-pixel adaptation: a response minus its own running baseline (not from the thesis)."""

from __future__ import annotations

import math

from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def adaptation_kernel(x, repeat, y, baseline, started, rate, warm_frames):
    h, w = x.shape
    if started[0] == 0.0:
        if repeat[0]:
            y[...] = 0.0
            return
        baseline[...] = x          # warm start: the first frame is the baseline
    if not repeat[0]:
        started[0] += 1.0          # the new frames seen, this one included
    if started[0] <= warm_frames:
        # warming up: the baseline is the mean of the frames seen so far (the best estimate
        # from so few), and nothing is reported as new until it has settled
        r = max(rate, 1.0 / started[0])
        for i in range(h):
            for j in range(w):
                y[i, j] = 0.0
                if not repeat[0]:
                    baseline[i, j] += r * (x[i, j] - baseline[i, j])
        return
    for i in range(h):
        for j in range(w):
            b = baseline[i, j]
            y[i, j] = x[i, j] - (b if b > 0.0 else 0.0)
            if not repeat[0]:
                baseline[i, j] = b + rate * (x[i, j] - b)


class Adaptation(Layer):
    """Adaptation (not from the thesis; for real dashcam video): ``y = x − [B]+``, per pixel.

    ``B(t) = B(t−1) + λ · (x(t) − B(t−1))`` is a running mean of the pixel's own response,
    updated on new frames only (not on a ``repeat``), with ``λ = 1 − exp(−Δt / time_constant)``; it
    starts from the first frame (warm start), so a scene that is already moving when the
    clip begins does not look new.  A response that stays — the steady parallax of the road
    and the roadside while driving straight — adapts away; one that appears and grows — an
    object coming at the camera — stands out for about a time constant.  Only a positive
    baseline is subtracted, so a pixel that usually sees nothing is not made more sensitive.

    ``warm_up`` (s, default 0: off): for the first ``warm_up`` seconds of new frames the
    output is 0 and the baseline is the plain mean of the frames seen so far
    (``λ = max(λ, 1/n)`` on the n-th), so that a clip that starts while driving is not
    alarmed on before its steady parallax has been learnt.
    """

    name = "adaptation"
    inputs = {"x": Port("frame", "the response to adapt"),
              "repeat": Port("flag", "true on a repeated frame (no update)", optional=True)}
    outputs = {"y": Port("frame", "x minus its positive running baseline")}
    state = ("baseline", "started")

    class Params(LayerParams):
        time_constant: float = param(0.67, gt=0, le=3600, unit="s", choice=True,
                                     doc="time constant of the baseline [choice: 0.67 s]")
        warm_up: float = param(0.0, ge=0, le=3600, unit="s", choice=True,
                               doc="seconds of new frames during which the output is 0 and "
                                   "the baseline is the mean so far (0: off) [choice]")

    @classmethod
    def state_shapes(cls, params, context):
        import numpy as np
        return {"baseline": ((context.height, context.width), np.dtype(np.float32)),
                "started": ((1,), np.dtype(np.float64))}   # new frames seen

    @staticmethod
    def constants(params, context):
        return (1.0 - math.exp(-1.0 / (params.time_constant * context.fps)),
                float(round(params.warm_up * context.fps)))

    kernel = adaptation_kernel
