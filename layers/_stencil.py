"""3×3 correlation kernels shared by the medulla layers (MODELS.md conventions).

``⊛ K`` in the thesis is a 3×3 correlation with zero padding.  The stencil is
written as a Numba loop because it runs inside fused per-frame kernels, where a
call out to OpenCV or SciPy is not possible.
"""

from __future__ import annotations

import numpy as np
from numba import njit

MEAN9 = np.full((3, 3), 1.0 / 9.0, dtype=np.float32)
RING8 = np.array([[1, 1, 1], [1, 0, 1], [1, 1, 1]], dtype=np.float32) / np.float32(8.0)
W8 = np.array([[1 / 8, 1 / 4, 1 / 8], [1 / 4, 0, 1 / 4], [1 / 8, 1 / 4, 1 / 8]], dtype=np.float32)

KERNELS = {"mean9": MEAN9, "ring8": RING8, "w8": W8}


@njit(cache=True, nogil=True)
def correlate3x3(src, weights, dst):
    """dst(y, x) = Σ_{i,j ∈ −1..1} src(y+i, x+j) · weights(i+1, j+1), zero outside the frame."""
    h, w = src.shape
    for y in range(h):
        for x in range(w):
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
            dst[y, x] = acc
