"""Directionally selective motion detector: four DSNNs (thesis 2.5.3, ref. [153]; Yue & Rind)."""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param

# preferred directions (dy, dx): right, left, up, down; the inhibition comes from the cells
# ahead along the preferred direction, which an edge moving the opposite (null) way passes first
DIRECTIONS = np.array([[0, 1], [0, -1], [-1, 0], [1, 0]], dtype=np.int64)


@njit(cache=True, nogil=True)
def _one_direction(p, p_previous, out, dy, dx, weights, w_i):
    h, w = p.shape
    for y in range(h):
        for x in range(w):
            inhibition = np.float32(0.0)
            for k in range(1, weights.shape[0] + 1):
                yy = y + k * dy
                xx = x + k * dx
                if 0 <= yy < h and 0 <= xx < w:
                    inhibition += weights[k - 1] * p_previous[yy, xx]
            s = p[y, x] - w_i * inhibition
            out[y, x] = s if s > 0 else np.float32(0.0)


@njit(cache=True, nogil=True)
def directional_motion_kernel(p, p_previous, cue, right, left, up, down, inhibitors, weights,
                              w_i, threshold):
    _one_direction(p, p_previous, right, inhibitors[0, 0], inhibitors[0, 1], weights, w_i)
    _one_direction(p, p_previous, left, inhibitors[1, 0], inhibitors[1, 1], weights, w_i)
    _one_direction(p, p_previous, up, inhibitors[2, 0], inhibitors[2, 1], weights, w_i)
    _one_direction(p, p_previous, down, inhibitors[3, 0], inhibitors[3, 1], weights, w_i)
    h, w = p.shape
    for y in range(h):
        for x in range(w):
            best = max(max(right[y, x], left[y, x]), max(up[y, x], down[y, x]))
            cue[y, x] = np.float32(1.0) if best > threshold else np.float32(0.0)


class DirectionalMotion(Layer):
    """Directionally selective motion detector (thesis 2.5.3 and 5.2.4, ref. [153]).

    Four direction-selective networks (rightward, leftward, upward, downward), each with
    asymmetric, one-frame-delayed lateral inhibition in the style of Barlow & Levick:
    ``S_d(x) = [P(x, t) − W_I · Σ_{k=1}^{n} w_k · P(x + k·d, t − 1)]+`` for preferred
    direction d: a cell is vetoed by the excitation its neighbours ahead of it (along d)
    received one frame earlier.  An edge moving against d has just passed those neighbours
    and is vetoed; an edge moving along d has not reached them yet and passes.  ``P`` is the luminance change ``|L(t) − L(t−1)|`` (connect ``p`` to a
    ``luminance_change`` node with ``absolute: true`` and ``p_previous`` to the same port
    through ``delay: 1``).  The binary motion-cue map is ``max_d S_d > threshold``.
    The span n = len(weights) and the weights ``w_k = 2^{1−k}`` **[choice]** and
    ``W_I = 1`` **[choice]** are the thesis-silent details.
    """

    name = "directional_motion"
    inputs = {"p": Port("frame", "luminance change P(t) = |L(t) − L(t−1)|"),
              "p_previous": Port("frame", "P(t − 1): the same port through a delay-1 edge")}
    outputs = {"cue": Port("frame", "binary motion cues (0/1)"),
               "right": Port("frame", "rightward-selective network S_R"),
               "left": Port("frame", "leftward-selective network S_L"),
               "up": Port("frame", "upward-selective network S_U"),
               "down": Port("frame", "downward-selective network S_D")}

    class Params(LayerParams):
        span: int = param(3, ge=1, le=32, unit="px", choice=True,
                          doc="cells on the null side that inhibit [choice: 3]")
        w_i: float = param(1.0, ge=0, choice=True, doc="inhibition weight W_I [choice: 1]")
        threshold: float = param(10.0, ge=0, unit="grey levels",
                                 doc="S above which a pixel is a motion cue")

    @staticmethod
    def constants(params, context):
        weights = np.array([2.0 ** (1 - k) for k in range(1, params.span + 1)], np.float32)
        # the inhibiting neighbours of preferred direction d sit at x + k·d
        return (DIRECTIONS, weights, np.float32(params.w_i), np.float32(params.threshold))

    kernel = directional_motion_kernel
