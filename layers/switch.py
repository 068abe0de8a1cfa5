"""Switches: route one of two inputs to the output by a flag, one layer per port kind."""

from __future__ import annotations

from numba import njit

from loomgraph import Layer, Port


@njit(cache=True, nogil=True)
def switch_value_kernel(select, a, b, out):
    if select[0]:
        out[0] = a[0]
    else:
        out[0] = b[0]


@njit(cache=True, nogil=True)
def switch_frame_kernel(select, a, b, out):
    src = a if select[0] else b
    h, w = out.shape
    for y in range(h):
        for x in range(w):
            out[y, x] = src[y, x]


_DOC = """

    ``out = a if select else b``, frame by frame.  Both branches are computed
    every frame (so each one's temporal state stays warm); the switch only
    chooses which one reaches the output.  Generic: the day/night graph uses
    it to route TPM by day and the dim-light model by night.
"""


class SwitchScalar(Layer):
    __doc__ = "Switch between two scalar streams by a flag." + _DOC
    name = "switch_scalar"
    inputs = {"select": Port("flag", "true: take a; false: take b"),
              "a": Port("scalar", "taken when select is true"),
              "b": Port("scalar", "taken when select is false")}
    outputs = {"out": Port("scalar", "the selected value")}
    kernel = switch_value_kernel


class SwitchFlag(Layer):
    __doc__ = "Switch between two flag streams by a flag." + _DOC
    name = "switch_flag"
    inputs = {"select": Port("flag", "true: take a; false: take b"),
              "a": Port("flag", "taken when select is true"),
              "b": Port("flag", "taken when select is false")}
    outputs = {"out": Port("flag", "the selected flag")}
    kernel = switch_value_kernel


class SwitchFrame(Layer):
    __doc__ = "Switch between two frame streams by a flag." + _DOC
    name = "switch_frame"
    inputs = {"select": Port("flag", "true: take a; false: take b"),
              "a": Port("frame", "taken when select is true"),
              "b": Port("frame", "taken when select is false")}
    outputs = {"out": Port("frame", "the selected frame")}
    kernel = switch_frame_kernel
