"""A generic gain on a frame: ``y = gain · x`` (e.g. P_M = 255 · M, thesis 6.12)."""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def scale_kernel(x, y, gain):
    h, w = x.shape
    for r in range(h):
        for c in range(w):
            y[r, c] = gain * x[r, c]


class Scale(Layer):
    """Multiply a frame by a constant gain: ``y = gain · x``.

    The dim-light LGMD1 model (thesis 6.12, MODELS.md §5) rescales the DLMCE
    motion-cue frame M ∈ [0, 1] to the grey-level range: ``P_M = 255 · M``.
    """

    name = "scale"
    inputs = {"x": Port("frame", "input frame")}
    outputs = {"y": Port("frame", "gain · x")}

    class Params(LayerParams):
        gain: float = param(1.0, doc="multiplicative gain (255 for P_M = 255 · M)")

    @staticmethod
    def constants(params, context):
        return (np.float32(params.gain),)

    kernel = scale_kernel
