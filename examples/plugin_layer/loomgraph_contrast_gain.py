"""An example plugin layer for loomgraph: a divisive contrast-gain control.

It is installed like any plugin (``pip install -e examples/plugin_layer``),
which registers it through the ``loomgraph.layers`` entry point named in this
folder's pyproject.toml.  Graph files then use ``layer: contrast_gain``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def contrast_gain_kernel(x, y, sigma):
    total = 0.0
    h, w = x.shape
    for i in range(h):
        for j in range(w):
            total += abs(x[i, j])
    scale = np.float32(1.0 / (sigma + total / (h * w)))
    for i in range(h):
        for j in range(w):
            y[i, j] = x[i, j] * scale


class ContrastGain(Layer):
    """Divisive contrast gain: ``y = x / (σ + mean|x|)``.

    Normalises a channel by its mean absolute activity, so a model's response
    depends less on the global contrast of the scene.
    """

    name = "contrast_gain"
    inputs = {"x": Port("frame", "any signed or rectified map")}
    outputs = {"y": Port("frame", "the normalised map")}

    class Params(LayerParams):
        sigma: float = param(1.0, gt=0, doc="semi-saturation constant σ (grey levels)")

    @staticmethod
    def constants(params, context):
        return (float(params.sigma),)

    kernel = contrast_gain_kernel
