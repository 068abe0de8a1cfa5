"""A1 ON/OFF rectification (thesis eq. 3.4–3.5)."""

from __future__ import annotations

from numba import njit

from loomgraph import Layer, LayerParams, Port


@njit(cache=True, nogil=True)
def on_off_kernel(p, on, off):
    h, w = p.shape
    for y in range(h):
        for x in range(w):
            v = p[y, x]
            if v > 0:
                on[y, x] = v
                off[y, x] = 0.0
            else:
                on[y, x] = 0.0
                off[y, x] = -v


class OnOff(Layer):
    """A1 ON/OFF rectification (thesis eq. 3.4–3.5).

    ``ON = [P]+`` and ``OFF = [−P]+``; the E and I cells of a channel carry the
    same value, so one output per channel feeds both.
    """

    name = "on_off"
    inputs = {"p": Port("frame", "signed luminance change P")}
    outputs = {"on": Port("frame", "ON channel [P]+"), "off": Port("frame", "OFF channel [−P]+")}
    Params = LayerParams
    kernel = on_off_kernel
