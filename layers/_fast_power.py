"""R3's power law ``I ^ n`` on a row of float32 pixels, vectorised, with a rounding check.

R3 (thesis eq. 5.2 / 6.1) evaluates ``ψ = I ^ n`` at every pixel.  For whole grey levels a
256-entry table does it (``dark_adaptation``'s ``lookup``); for fractional levels (a
rendered stimulus, an interpolated frame) the formula runs per pixel, and libm's ``pow`` is
a call that the compiler cannot vectorise: 10 ns a pixel, about 70 % of the dim-light model's
time on such input.  Written by hand because Numba's ``**`` is that call, and no library
gives a vectorisable power inside a jitted loop (this llvmlite has no SVML).

:func:`power_row` computes ``I ^ n = 2 ^ (n · log2 I)`` from the float32 bits of ``I``:
exponent and mantissa from the bits, ``log`` of the mantissa by the atanh series, ``2 ^ f``
by its Taylor series, ``2 ^ k`` from bits again.  Measured against libm, its relative error
is below 2.2e-14 for 1e-35 < I < 255 and 0.01 ≤ n ≤ 4 (``tests/builtin_layers/
test_fast_power.py``); :data:`RELATIVE_ERROR` allows 50 times that.

The layer's output is float32 (or whole levels), far coarser than that error.  So
:func:`certain` decides per pixel whether the output is sure to round to the value libm's
``pow`` gives: if ``r − E`` and ``r + E`` round to the same output value, where ``E`` bounds
the difference of the two float64 evaluations, the libm one rounds there too (rounding is
monotone).  The few pixels where it is not sure (0.14 % of the bench's panning frames; more
when the frame's range of ψ' is narrow, since the bound grows as 1 / span) are recomputed
with libm.  The layer's numbers therefore equal the libm
formula's bit for bit, and ``tests/builtin_layers/test_dark_adaptation.py`` checks that.
"""

from __future__ import annotations

import numpy as np
from numba import njit

RELATIVE_ERROR = 1e-12       # bound on |power_row − libm pow| / libm pow (measured: 2.2e-14)
_SQRT2 = 1.4142135623730951
_LOG2E = 1.4426950408889634
_LN2 = 0.6931471805599453
_MANTISSA = 1.0 / 8388608.0  # 2^-23
# 1.5 · 2^52 + 1023: adding it to a whole float k (|k| < 2^51) leaves k + 1023 in the low
# bits of the sum's mantissa
_EXPONENT_MAGIC = 6755399441055744.0 + 1023.0


# error_model="numpy": a division without Python's ZeroDivisionError test, which would stop
# the loop from being vectorised (the divisors here are never 0).
@njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def power_row(bits, n, out, scale_bits):
    """``out[x] = I[x] ^ n`` for the float32 pixels whose bits are ``bits`` (int32).

    Valid for normal positive float32 values (biased exponent 1..254); the caller handles
    zeros, subnormals and non-finite values.  ``scale_bits``: int64 scratch of the row's
    length.

    The work is split into short loops (mantissa and exponent; log2; exp2; the scale 2^k)
    rather than one: each polynomial is a chain of dependent multiply-adds, and a short
    loop lets the processor overlap more pixels' chains (on AVX2, 64 -> 30 µs a 96 x 128
    frame).  Every integer step stays in 32 bits or is done on float bits, so that each
    loop is vectorised without AVX-512's 64-bit conversions."""
    w = bits.shape[0]
    scratch = scale_bits.view(np.float64)
    for x in range(w):
        b = bits[x]
        e = np.int32((b >> 23) & 0xFF) - np.int32(127)
        m = 1.0 + np.int32(b & 0x7FFFFF) * _MANTISSA    # I = m · 2^e, 1 ≤ m < 2
        big = m > _SQRT2
        m = m * 0.5 if big else m                       # √½ < m ≤ √2
        scratch[x] = np.float64(e) + (1.0 if big else 0.0)
        out[x] = (m - 1.0) / (m + 1.0)                  # ln m = 2 atanh s, |s| < 0.172
    for x in range(w):
        s = out[x]
        z = s * s
        p = 1.0 / 17.0
        p = p * z + 1.0 / 15.0
        p = p * z + 1.0 / 13.0
        p = p * z + 1.0 / 11.0
        p = p * z + 1.0 / 9.0
        p = p * z + 1.0 / 7.0
        p = p * z + 1.0 / 5.0
        p = p * z + 1.0 / 3.0
        p = p * z + 1.0
        out[x] = n * scratch[x] + n * (2.0 * s * p * _LOG2E)   # y = n · log2 I
    for x in range(w):
        y = out[x]
        k = np.floor(y)
        g = (y - k - 0.5) * _LN2                        # 2^(y − k) = √2 · e^g, |g| ≤ 0.347
        q = 1.0 / 479001600.0
        q = q * g + 1.0 / 39916800.0
        q = q * g + 1.0 / 3628800.0
        q = q * g + 1.0 / 362880.0
        q = q * g + 1.0 / 40320.0
        q = q * g + 1.0 / 5040.0
        q = q * g + 1.0 / 720.0
        q = q * g + 1.0 / 120.0
        q = q * g + 1.0 / 24.0
        q = q * g + 1.0 / 6.0
        q = q * g + 0.5
        q = q * g + 1.0
        q = q * g + 1.0
        out[x] = q * _SQRT2
        scratch[x] = k + _EXPONENT_MAGIC                # k + 1023 in the low mantissa bits
    for x in range(w):
        scale_bits[x] = scale_bits[x] << 52             # 2^k as float64 bits
    for x in range(w):
        out[x] *= scratch[x]


@njit(cache=True, nogil=True)
def certain(r, bound, quantize, float32_output):
    """True if every value within ``bound`` of ``r`` gives the same output: the same
    float32 (``float32_output``), the same whole level (``quantize``), or — for a float64
    output, which keeps every bit — never.  Branch-free, so that a loop calling it is
    vectorised."""
    lo = r - bound
    hi = r + bound
    same_level = np.floor(lo + 0.5) == np.floor(hi + 0.5)
    same_float32 = (np.float32(lo) == np.float32(hi)) & float32_output
    return same_level if quantize else same_float32
