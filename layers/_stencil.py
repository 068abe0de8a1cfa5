"""3×3 correlation kernels shared by the medulla layers (MODELS.md conventions).

``⊛ K`` in the thesis is a 3×3 correlation with zero padding.  The stencil is
written as a Numba loop because it runs inside fused per-frame kernels, where a
call out to OpenCV or SciPy is not possible.

Every output pixel is the sum of its in-frame neighbours' products taken in
the fixed order (i, j) = (−1, −1), (−1, 0), … (1, 1), starting from 0.  The
rows are written out without bound tests (one loop for the interior, the first
and last pixel apart) so that Numba vectorises them across x.  Both give the same
float32 sum in the same order, so the result is bit-identical to the plain
triple loop.
"""

from __future__ import annotations

import numpy as np
from numba import njit

MEAN9 = np.full((3, 3), 1.0 / 9.0, dtype=np.float32)
RING8 = np.array([[1, 1, 1], [1, 0, 1], [1, 1, 1]], dtype=np.float32) / np.float32(8.0)
W8 = np.array([[1 / 8, 1 / 4, 1 / 8], [1 / 4, 0, 1 / 4], [1 / 8, 1 / 4, 1 / 8]], dtype=np.float32)

KERNELS = {"mean9": MEAN9, "ring8": RING8, "w8": W8}


@njit(cache=True, nogil=True)
def _pixel(src, weights, y, x):
    """The zero-padded correlation at one pixel (the general path, used on the border)."""
    h, w = src.shape
    acc = np.float32(0.0)
    for i in range(-1, 2):
        yy = y + i
        if yy < 0 or yy >= h:
            continue
        for j in range(-1, 2):
            xx = x + j
            if xx < 0 or xx >= w:
                continue
            acc += src[yy, xx] * weights[i + 1, j + 1]
    return acc


@njit(cache=True, nogil=True)
def _row(above, mid, below, w0, w1, w2, dst, has_above, has_below):
    """One edge row (the first or last, or any row when w < 3) from up to three source
    rows; a missing row's terms are skipped.

    ``w0, w1, w2`` are the weight rows for the rows above, at and below.  The
    terms are added in the order of :func:`_pixel`, so the sums are identical."""
    w = dst.shape[0]
    zero = np.float32(0.0)
    if w < 3:
        for x in range(w):
            acc = zero
            for j in range(-1, 2):
                if 0 <= x + j < w:
                    if has_above:
                        acc += above[x + j] * w0[j + 1]
            for j in range(-1, 2):
                if 0 <= x + j < w:
                    acc += mid[x + j] * w1[j + 1]
            for j in range(-1, 2):
                if 0 <= x + j < w:
                    if has_below:
                        acc += below[x + j] * w2[j + 1]
            dst[x] = acc
        return
    # x = 0: no column x − 1
    acc = zero
    if has_above:
        acc += above[0] * w0[1]
        acc += above[1] * w0[2]
    acc += mid[0] * w1[1]
    acc += mid[1] * w1[2]
    if has_below:
        acc += below[0] * w2[1]
        acc += below[1] * w2[2]
    dst[0] = acc
    a0, a1, a2 = w0[0], w0[1], w0[2]
    m0, m1, m2 = w1[0], w1[1], w1[2]
    c0, c1, c2 = w2[0], w2[1], w2[2]
    if has_above and has_below:
        for x in range(1, w - 1):
            acc = zero
            acc += above[x - 1] * a0
            acc += above[x] * a1
            acc += above[x + 1] * a2
            acc += mid[x - 1] * m0
            acc += mid[x] * m1
            acc += mid[x + 1] * m2
            acc += below[x - 1] * c0
            acc += below[x] * c1
            acc += below[x + 1] * c2
            dst[x] = acc
    elif has_below:
        for x in range(1, w - 1):
            acc = zero
            acc += mid[x - 1] * m0
            acc += mid[x] * m1
            acc += mid[x + 1] * m2
            acc += below[x - 1] * c0
            acc += below[x] * c1
            acc += below[x + 1] * c2
            dst[x] = acc
    elif has_above:
        for x in range(1, w - 1):
            acc = zero
            acc += above[x - 1] * a0
            acc += above[x] * a1
            acc += above[x + 1] * a2
            acc += mid[x - 1] * m0
            acc += mid[x] * m1
            acc += mid[x + 1] * m2
            dst[x] = acc
    else:
        for x in range(1, w - 1):
            acc = zero
            acc += mid[x - 1] * m0
            acc += mid[x] * m1
            acc += mid[x + 1] * m2
            dst[x] = acc
    # x = w − 1: no column x + 1
    e = w - 1
    acc = zero
    if has_above:
        acc += above[e - 1] * w0[0]
        acc += above[e] * w0[1]
    acc += mid[e - 1] * w1[0]
    acc += mid[e] * w1[1]
    if has_below:
        acc += below[e - 1] * w2[0]
        acc += below[e] * w2[1]
    dst[e] = acc


@njit(cache=True, nogil=True)
def correlate3x3_rows(src, weights, dst, y0, y1):
    """Rows y0 ≤ y < y1 of ``dst = src ⊛ weights`` (zero outside the frame)."""
    h, w = src.shape
    a0, a1, a2 = weights[0, 0], weights[0, 1], weights[0, 2]
    m0, m1, m2 = weights[1, 0], weights[1, 1], weights[1, 2]
    c0, c1, c2 = weights[2, 0], weights[2, 1], weights[2, 2]
    zero = np.float32(0.0)
    for y in range(y0, y1):
        if w < 3 or y == 0 or y == h - 1:
            above = src[y - 1] if y > 0 else src[y]
            below = src[y + 1] if y < h - 1 else src[y]
            _row(above, src[y], below, weights[0], weights[1], weights[2], dst[y], y > 0, y < h - 1)
            continue
        above = src[y - 1]
        mid = src[y]
        below = src[y + 1]
        d = dst[y]
        acc = zero
        acc += above[0] * a1
        acc += above[1] * a2
        acc += mid[0] * m1
        acc += mid[1] * m2
        acc += below[0] * c1
        acc += below[1] * c2
        d[0] = acc
        for x in range(1, w - 1):
            acc = zero
            acc += above[x - 1] * a0
            acc += above[x] * a1
            acc += above[x + 1] * a2
            acc += mid[x - 1] * m0
            acc += mid[x] * m1
            acc += mid[x + 1] * m2
            acc += below[x - 1] * c0
            acc += below[x] * c1
            acc += below[x + 1] * c2
            d[x] = acc
        e = w - 1
        acc = zero
        acc += above[e - 1] * a0
        acc += above[e] * a1
        acc += mid[e - 1] * m0
        acc += mid[e] * m1
        acc += below[e - 1] * c0
        acc += below[e] * c1
        d[e] = acc


@njit(cache=True, nogil=True)
def correlate3x3(src, weights, dst):
    """dst(y, x) = Σ_{i,j ∈ −1..1} src(y+i, x+j) · weights(i+1, j+1), zero outside the frame."""
    correlate3x3_rows(src, weights, dst, 0, src.shape[0])


@njit(cache=True, nogil=True)
def row_sum(row, scratch):
    """Σ of one row in float64, in a fixed order: eight partial sums (x mod 8), combined
    pairwise, then the last n mod 8 values.  Fixed, so a frame total built from row sums
    in row order does not depend on how the rows were split among threads.

    ``scratch`` is a float64 array at least as long as the row: the row is widened
    into it first (a vectorised loop), which makes the sum about a third faster than
    widening term by term; the value is the same."""
    n = row.shape[0]
    for x in range(n):
        scratch[x] = row[x]
    s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = 0.0
    full = n - n % 8
    for x in range(0, full, 8):
        s0 += scratch[x]
        s1 += scratch[x + 1]
        s2 += scratch[x + 2]
        s3 += scratch[x + 3]
        s4 += scratch[x + 4]
        s5 += scratch[x + 5]
        s6 += scratch[x + 6]
        s7 += scratch[x + 7]
    rest = 0.0
    for x in range(full, n):
        rest += scratch[x]
    return ((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7)) + rest


@njit(cache=True, nogil=True)
def row_abs_sum(row, scratch):
    """Σ |row| in float64, in the same fixed order as :func:`row_sum`.

    The reduction is :func:`row_sum`'s, written out again on purpose: shared through a
    helper (called or inlined), it cost TPM 3–5 % of its frame rate (`loomgraph bench
    tpm --serial`), and a factory closure defeats Numba's on-disk cache."""
    n = row.shape[0]
    for x in range(n):
        scratch[x] = abs(row[x])
    s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = 0.0
    full = n - n % 8
    for x in range(0, full, 8):
        s0 += scratch[x]
        s1 += scratch[x + 1]
        s2 += scratch[x + 2]
        s3 += scratch[x + 3]
        s4 += scratch[x + 4]
        s5 += scratch[x + 5]
        s6 += scratch[x + 6]
        s7 += scratch[x + 7]
    rest = 0.0
    for x in range(full, n):
        rest += scratch[x]
    return ((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7)) + rest


@njit(cache=True, nogil=True)
def row_max(row):
    """The largest value of a row (−inf for an empty row); NaNs are ignored.

    Eight running maxima (x mod 8) then combined: the maximum does not depend
    on the order, and the independent chains run about three times faster."""
    m0 = m1 = m2 = m3 = m4 = m5 = m6 = m7 = np.float32(-np.inf)
    n = row.shape[0]
    for b in range(n // 8):
        x = 8 * b
        v0, v1, v2, v3 = row[x], row[x + 1], row[x + 2], row[x + 3]
        v4, v5, v6, v7 = row[x + 4], row[x + 5], row[x + 6], row[x + 7]
        m0 = v0 if v0 > m0 else m0
        m1 = v1 if v1 > m1 else m1
        m2 = v2 if v2 > m2 else m2
        m3 = v3 if v3 > m3 else m3
        m4 = v4 if v4 > m4 else m4
        m5 = v5 if v5 > m5 else m5
        m6 = v6 if v6 > m6 else m6
        m7 = v7 if v7 > m7 else m7
    for x in range(8 * (n // 8), n):
        v = row[x]
        m0 = v if v > m0 else m0
    a = m0 if m0 > m1 else m1
    b = m2 if m2 > m3 else m3
    c = m4 if m4 > m5 else m5
    d = m6 if m6 > m7 else m7
    a = a if a > b else b
    c = c if c > d else d
    return a if a > c else c
