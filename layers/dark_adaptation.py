"""R3 dark adaptation, in colour (thesis 4.1–4.5) and in grey (5.1–5.4, 6.1–6.4)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param

from ._fast_power import RELATIVE_ERROR, certain, power_row


@njit(cache=True, nogil=True)
def normalised_response(v, n, mean):
    """Steps 1–2 for one pixel value: ``ψ = I^n``, ``ψ' = ψ / (ψ + I_m)`` (0 when both are 0)."""
    if v < 0.0:  # grey levels are 0..255; a negative value is treated as black
        v = 0.0
    psi = v ** n
    den = psi + mean
    return psi / den if den > 0.0 else 0.0


@njit(cache=True, nogil=True)
def adapted_value(v, n, mean, f_lo, span, out_scale, quantize):
    """Step 3 and the output scale for one pixel value: ``out_scale · (ψ' − min ψ') / span``."""
    r = out_scale * ((normalised_response(v, n, mean) - f_lo) / span)
    return math.floor(r + 0.5) if quantize else r


@njit(cache=True, nogil=True)
def channel_plan(total, count, lo, hi, n, out_scale, quantize, use_lut, whole, table):
    """Per-channel constants from the frame statistics: (mean, min ψ', span, flat, lookup).

    The channel mean I_m is of the RAW input.  ψ' is non-decreasing in I, so its min and max
    over the frame are ψ' of the darkest and brightest pixel.  When every pixel is a whole
    grey level 0..255 (uint8 input) and ``use_lut`` is set, ``table`` receives the 256
    possible outputs; both paths evaluate the same float64 expression, so they agree exactly.
    """
    mean = total / count
    f_lo = normalised_response(lo, n, mean)
    span = normalised_response(hi, n, mean) - f_lo
    flat = not span > 0.0                  # a flat channel: I' = 0 where max = min
    lookup = use_lut and whole and not flat
    if lookup:
        for v in range(256):
            table[v] = adapted_value(np.float64(v), n, mean, f_lo, span, out_scale, quantize)
    return mean, f_lo, span, flat, lookup


@njit(cache=True, nogil=True)
def is_whole_level(v):
    return 0.0 <= v <= 255.0 and v == math.floor(v)


@njit(cache=True, nogil=True)
def dark_adaptation_rgb_kernel(rgb, enhanced, exponents, out_scale, quantize, use_lut):
    h, w, _ = rgb.shape
    total = np.zeros(3)
    lo = np.full(3, math.inf)
    hi = np.full(3, -math.inf)
    whole = np.ones(3, np.bool_)
    for y in range(h):                     # pass 1: the statistics of the raw channels
        for x in range(w):
            for c in range(3):
                v = np.float64(rgb[y, x, c])
                total[c] += v
                lo[c] = min(lo[c], v)
                hi[c] = max(hi[c], v)
                if whole[c] and not is_whole_level(v):
                    whole[c] = False
    tables = np.empty((3, 256))
    mean = np.empty(3)
    f_lo = np.empty(3)
    span = np.empty(3)
    flat = np.empty(3, np.bool_)
    lookup = np.empty(3, np.bool_)
    for c in range(3):
        mean[c], f_lo[c], span[c], flat[c], lookup[c] = channel_plan(
            total[c], h * w, lo[c], hi[c], exponents[c], out_scale, quantize, use_lut,
            whole[c], tables[c])
    for y in range(h):                     # pass 2: steps 1-3 by table or by formula
        for x in range(w):
            for c in range(3):
                if flat[c]:
                    enhanced[y, x, c] = 0.0
                elif lookup[c]:
                    enhanced[y, x, c] = tables[c, int(rgb[y, x, c])]
                else:
                    enhanced[y, x, c] = adapted_value(np.float64(rgb[y, x, c]), exponents[c],
                                                      mean[c], f_lo[c], span[c], out_scale,
                                                      quantize)


@njit(cache=True, nogil=True, error_model="numpy")
def _formula_candidates(src, out, n, mean, f_lo, span, out_scale, quantize, float32_output,
                        single, psi, scale_bits, sure):
    """Steps 1–3 by the vectorised power law (:mod:`._fast_power`) for one row, into
    ``out``, and whether each value is ``sure`` to be libm's output; no division by 0 is
    possible where ``sure`` is set.

    After the power the steps are the formula's, except that ``out_scale / span`` is one
    factor: that is two roundings, as the formula's division and product are, so the
    same bound holds (:func:`._fast_power.certain`)."""
    w = src.shape[0]
    for x in range(w):
        single[x] = np.float32(src[x])
    power_row(single.view(np.int32), n, psi, scale_bits)
    scale = out_scale / span
    slack = scale * (RELATIVE_ERROR + 2e-15)
    for x in range(w):
        v = np.float64(src[x])
        p = psi[x]
        den = p + mean
        # the fast power holds for positive normal float32 values
        sure[x] = (np.float64(single[x]) == v) & (v >= 1.1754943508222875e-38) & \
            (v <= 3.4028234663852886e+38) & (den > 0.0)
        psi[x] = (p / den - f_lo) * scale
    # the check is on the unrounded value: whether it is sure of the rounding; the error
    # bound holds for a non-negative frame mean
    usable = mean >= 0.0
    for x in range(w):
        q = psi[x]
        sure[x] &= usable & certain(q, slack + abs(q) * 2e-15, quantize, float32_output)
        out[x] = np.floor(q + 0.5) if quantize else q


@njit(cache=True, nogil=True)
def _formula_frame(luminance, l_o, n, mean, f_lo, span, out_scale, quantize):
    """Pass 2 by formula (fractional levels): the vectorised power law where its output is
    sure to equal libm's, libm's ``pow`` (``adapted_value``) at the other pixels."""
    w = luminance.shape[1]
    single = np.empty(w, np.float32)
    psi = np.empty(w)
    scale_bits = np.empty(w, np.int64)
    sure = np.empty(w, np.bool_)
    float32_output = l_o.itemsize == 4          # a frame port is float32
    for y in range(luminance.shape[0]):
        row = l_o[y]
        _formula_candidates(luminance[y], row, n, mean, f_lo, span, out_scale, quantize,
                            float32_output, single, psi, scale_bits, sure)
        for x in range(w):
            if not sure[x]:
                row[x] = adapted_value(np.float64(luminance[y, x]), n, mean, f_lo, span,
                                       out_scale, quantize)


@njit(cache=True, nogil=True)
def dark_adaptation_grey_kernel(luminance, l_o, n, out_scale, quantize, use_lut):
    h, w = luminance.shape
    total = 0.0
    lo = math.inf
    hi = -math.inf
    whole = True
    for y in range(h):
        for x in range(w):
            v = np.float64(luminance[y, x])
            total += v
            lo = min(lo, v)
            hi = max(hi, v)
            if whole and not is_whole_level(v):
                whole = False
    table = np.empty(256)
    mean, f_lo, span, flat, lookup = channel_plan(total, h * w, lo, hi, n, out_scale, quantize,
                                                  use_lut, whole, table)
    if flat:
        l_o[...] = 0.0
    elif lookup:
        for y in range(h):
            for x in range(w):
                l_o[y, x] = table[int(luminance[y, x])]
    else:
        _formula_frame(luminance, l_o, n, mean, f_lo, span, out_scale, quantize)


DOC_STEPS = """
    Per channel c, with ``I_c`` the raw input (0..255):

    1. power law ``ψ_c = I_c ^ n_c`` (4.2 / 5.2 / 6.1);
    2. divisive normalisation ``ψ'_c = ψ_c / (ψ_c + I_mc)`` where ``I_mc`` is
       the mean of the RAW input channel, not of ψ_c (4.4 / 5.3 / 6.2–6.3);
    3. adaptive rescaling ``I'_c = (ψ'_c − min ψ'_c) / (max ψ'_c − min ψ'_c)``,
       0 where max = min (4.5 / 5.4 / 6.4).

    The output is ``out_scale · I'_c``, rounded half up to whole grey levels
    when ``quantize`` is set (uint8 output).  For whole grey levels 0..255
    every step is a function of the pixel value once ``I_mc`` is known, so
    with ``lookup: true`` a 256-entry table per channel computes it exactly.
"""


class ColourExponents(LayerParams):
    """The power-law exponents of the three colour channels (eq. 4.2a–c)."""

    n_r: float = param(0.6, gt=0, le=4, doc="power-law exponent n_R of the red channel (4.2a)")
    n_g: float = param(0.5, gt=0, le=4, doc="power-law exponent n_G of the green channel (4.2b)")
    n_b: float = param(0.4, gt=0, le=4, doc="power-law exponent n_B of the blue channel (4.2c)")

    def exponents(self) -> np.ndarray:
        return np.array([self.n_r, self.n_g, self.n_b], np.float64)


class DarkAdaptation(Layer):
    __doc__ = """R3 dark adaptation of a colour image (thesis eq. 4.1–4.5; MODELS.md R3).
""" + DOC_STEPS + """
    Colour enhancement (chapter 4): ``n_R, n_G, n_B = 0.6, 0.5, 0.4`` and
    ``255 · I'_c`` as uint8 RGB.
"""

    name = "dark_adaptation"
    inputs = {"rgb": Port("rgb", "colour image, 0..255 per channel")}
    outputs = {"enhanced": Port("rgb", "dark-adapted image, 0..out_scale per channel")}

    class Params(ColourExponents):
        out_scale: float = param(255.0, gt=0, doc="output = out_scale · I' (255: grey levels)")
        quantize: bool = param(True, doc="round the output to whole levels (uint8 RGB output)")
        lookup: bool = param(True, doc="use the exact 256-entry table for whole-level input")

    @staticmethod
    def constants(params, context):
        return (params.exponents(), float(params.out_scale), bool(params.quantize), bool(params.lookup))

    kernel = dark_adaptation_rgb_kernel


class DarkAdaptationGrey(Layer):
    __doc__ = """R3 dark adaptation of a grey frame (thesis eq. 5.1–5.4, 6.1–6.4; MODELS.md R3).
""" + DOC_STEPS + """
    The DLMCE L layer uses ``n = 0.4`` and outputs ``L_o ∈ [0, 1]``
    (``out_scale: 1``, ``quantize: false``).
"""

    name = "dark_adaptation_grey"
    inputs = {"luminance": Port("frame", "grey frame, 0..255")}
    outputs = {"l_o": Port("frame", "dark-adapted luminance L_o, 0..out_scale")}

    class Params(LayerParams):
        n: float = param(0.4, gt=0, le=4, doc="power-law exponent n (5.2 / 6.1, Table 5.1)")
        out_scale: float = param(1.0, gt=0, doc="output = out_scale · I' (1: L_o in [0, 1])")
        quantize: bool = param(False, doc="round the output to whole levels")
        lookup: bool = param(True, doc="use the exact 256-entry table for whole-level input")

    @staticmethod
    def constants(params, context):
        return (float(params.n), float(params.out_scale), bool(params.quantize),
                bool(params.lookup))

    kernel = dark_adaptation_grey_kernel
