"""R3 dark adaptation of a uint8 colour image, in two passes over the bytes (thesis 4.1–4.5)."""

from __future__ import annotations

import numpy as np
from numba import njit

from loomgraph import Layer, Port

from .dark_adaptation import DOC_STEPS, ColourExponents, channel_plan

LEVELS = 256


@njit(cache=True, nogil=True)
def channel_statistics(flat):
    """Pass 1 over interleaved RGB bytes: per channel the sum, the darkest and the brightest
    level.  The three channels are read as one stride-3 stream (which the compiler vectorises)."""
    n = flat.size // 3
    s0 = s1 = s2 = np.uint64(0)
    lo0 = lo1 = lo2 = np.uint8(255)
    hi0 = hi1 = hi2 = np.uint8(0)
    for i in range(n):
        r, g, b = flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]
        s0 += r
        s1 += g
        s2 += b
        lo0, lo1, lo2 = min(lo0, r), min(lo1, g), min(lo2, b)
        hi0, hi1, hi2 = max(hi0, r), max(hi1, g), max(hi2, b)
    return (np.array([s0, s1, s2], np.float64), np.array([lo0, lo1, lo2], np.float64),
            np.array([hi0, hi1, hi2], np.float64))


@njit(cache=True, nogil=True)
def apply_tables(flat, out, tables):
    """Pass 2: every byte through its channel's 256-entry table."""
    for i in range(flat.size // 3):
        out[3 * i] = tables[0, flat[3 * i]]
        out[3 * i + 1] = tables[1, flat[3 * i + 1]]
        out[3 * i + 2] = tables[2, flat[3 * i + 2]]


@njit(cache=True, nogil=True)
def dark_adaptation_u8_kernel(rgb, enhanced, exponents):
    flat = np.ascontiguousarray(rgb).reshape(-1)
    total, lo, hi = channel_statistics(flat)
    count = flat.size // 3
    tables = np.zeros((3, LEVELS), np.uint8)      # a flat channel stays 0 (I' = 0, eq. 4.5)
    levels = np.empty(LEVELS)
    for c in range(3):
        # the float layer's per-channel plan and table (eq. 4.2-4.5, rounded half up)
        _, _, _, _, lookup = channel_plan(total[c], count, lo[c], hi[c], exponents[c], 255.0,
                                          True, True, True, levels)
        if lookup:
            for v in range(LEVELS):
                tables[c, v] = np.uint8(levels[v])
    out = np.ascontiguousarray(enhanced)
    apply_tables(flat, out.reshape(-1), tables)
    if out.ctypes.data != enhanced.ctypes.data:   # a strided output: copy the result in
        enhanced[...] = out


class DarkAdaptationU8(Layer):
    __doc__ = """R3 dark adaptation of a uint8 colour image (thesis eq. 4.1–4.5; MODELS.md R3).
""" + DOC_STEPS + """
    The chapter-4 enhancer at memory speed: ``rgb[u8]`` in, ``rgb[u8]`` out, always
    ``out_scale: 255`` and quantised — the numbers of ``dark_adaptation`` (the float32
    layer, for float images) with its defaults, bit for bit.  Two passes over the
    bytes: the channels' sums, minima and maxima, then one 256-entry table per channel;
    no float copy of the image is made.
"""

    name = "dark_adaptation_u8"
    inputs = {"rgb": Port("rgb[u8]", "colour image, whole levels 0..255")}
    outputs = {"enhanced": Port("rgb[u8]", "dark-adapted image, levels 0..255")}

    Params = ColourExponents

    @staticmethod
    def constants(params, context):
        return (params.exponents(),)

    kernel = dark_adaptation_u8_kernel
