"""Luma of a colour frame: the grey level every frame graph sees (ITU-R BT.601 weights)."""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port


@njit(cache=True, nogil=True)
def luma_kernel(rgb, luminance):
    h, w = luminance.shape
    for y in range(h):
        for x in range(w):
            luminance[y, x] = (np.float32(0.299) * rgb[y, x, 0] + np.float32(0.587) * rgb[y, x, 1]
                               + np.float32(0.114) * rgb[y, x, 2])


class Luma(Layer):
    """Grey level of a colour frame: ``Y = 0.299 R + 0.587 G + 0.114 B``.

    The same weights the media layer uses to feed ``frame`` inputs, so an enhancer (rgb in,
    rgb out) can sit in front of any grey-level model: ``rgb → enhancer → luma → model``.
    """

    name = "luma"
    inputs = {"rgb": Port("rgb", "colour frame, 0..255")}
    outputs = {"luminance": Port("frame", "grey level, 0..255")}
    Params = LayerParams

    kernel = luma_kernel
