"""A5 temporal summation, the DLMCE M layer (thesis eq. 5.17, 6.17)."""

from __future__ import annotations

from numba import njit

from loomgraph import Layer, Port


@njit(cache=True, nogil=True)
def temporal_summation_kernel(s1, s2, s3, m):
    h, w = m.shape
    for y in range(h):
        for x in range(w):
            m[y, x] = (s1[y, x] + s2[y, x] + s3[y, x]) / 3.0


class TemporalSummation(Layer):
    """A5 temporal summation, the DLMCE M layer (thesis eq. 5.17, 6.17).

    ``M(t) = (Ŝ_1 + Ŝ_2 + Ŝ_3) / 3``: the fraction of the three S cells
    (delays of 1, 2 and 3 frames) that fired, M ∈ {0, 1/3, 2/3, 1}.
    """

    name = "temporal_summation"
    inputs = {"s1": Port("frame", "Ŝ_1"), "s2": Port("frame", "Ŝ_2"), "s3": Port("frame", "Ŝ_3")}
    outputs = {"m": Port("frame", "motion cues M ∈ [0, 1]")}

    kernel = temporal_summation_kernel
