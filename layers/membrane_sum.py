"""B2 membrane sum (thesis eq. 6.22; Rind & Bramwell, Yue & Rind)."""

from __future__ import annotations

from numba import njit

from loomgraph import Layer, Port


@njit(cache=True, nogil=True)
def membrane_sum_kernel(x, mp):
    total = 0.0
    h, w = x.shape
    for y in range(h):
        for c in range(w):
            total += abs(x[y, c])
    mp[0] = total


class MembraneSum(Layer):
    """B2 membrane sum (thesis eq. 6.22; MODELS.md B2): ``MP = Σ |X|``.

    Sums the absolute value of every cell of the input frame (the S layer in
    chapter 6, or the G layer in Yue & Rind 2006) into one membrane potential.
    """

    name = "membrane_sum"
    inputs = {"x": Port("frame", "cells to sum (S or G layer)")}
    outputs = {"mp": Port("scalar", "membrane potential MP = Σ|X|")}

    kernel = membrane_sum_kernel
