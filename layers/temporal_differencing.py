"""Temporal differencing, a motion-cue baseline (thesis 5.2.4 [144]; MODELS.md §8)."""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def temporal_differencing_kernel(luminance, d, cue, t, threshold):
    h, w = d.shape
    for y in range(h):
        for x in range(w):
            v = abs(luminance[0, y, x] - luminance[1, y, x]) if t > 0 else 0.0
            d[y, x] = v
            cue[y, x] = 1.0 if v > threshold else 0.0


class TemporalDifferencing(Layer):
    """Temporal differencing (thesis 5.2.4, ref. [144]; MODELS.md §8).

    ``D(t) = |I(t) − I(t−1)|`` (0 at t = 0), and a motion cue where
    ``D > threshold``.  The thesis compares DLMCE against it with and without
    low-light enhancement in front (Table 5.2).
    """

    name = "temporal_differencing"
    inputs = {"luminance": Port("frame", "grey frame I", window=2)}
    outputs = {"d": Port("frame", "absolute frame difference |I(t) − I(t−1)|"),
               "cue": Port("frame", "motion cue: 1 where the difference exceeds the threshold")}
    uses_frame_index = True

    class Params(LayerParams):
        threshold: float = param(10.0, ge=0, unit="grey levels",
                                 doc="difference above which a pixel is a motion cue")

    @staticmethod
    def constants(params, context):
        return (np.float32(params.threshold),)

    kernel = temporal_differencing_kernel
