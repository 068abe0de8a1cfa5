"""An aggregation multigrid preconditioner for weighted grid Laplacians (for CG).

The operator is the one of :mod:`._weighted_smoothing` on an (H, W) pixel grid,

    (A x)(i, j) = μ x + Σ_{neighbours n} w_{(i,j),n} (x(i, j) − x(n)),

with ``wx[i, j]`` the weight of the edge (i, j)–(i, j+1) and ``wy[i, j]`` of (i, j)–(i+1, j)
(the last column of ``wx`` and the last row of ``wy`` are unused).  LIME's and BIMEF's
weights span six decades (flat regions ~10⁶, edges ~1), so plain CG or a diagonal
preconditioner needs thousands of iterations.

Each coarse level aggregates 2 × 2 pixels and takes the Galerkin operator ``Pᵀ A P`` of
the piecewise-constant interpolation ``P``.  That is again such a grid operator: a coarse
pixel's μ is the sum of its four, and a coarse edge's weight is the sum of the fine edges
crossing it, so the hierarchy costs one pass per level and a third of the fine level's
memory.  One V-cycle (red-black Gauss–Seidel, forward before and backward after, a dense
solve at the coarsest level) is a symmetric positive definite preconditioner, as CG needs.
"""

from __future__ import annotations

import numpy as np
from numba import njit

COARSEST = 64          # unknowns at which the coarsest level is solved densely


@njit(cache=True)
def apply(x, mu, wx, wy, out):
    """``out = A x``."""
    h, w = x.shape
    for i in range(h):
        for j in range(w):
            c = x[i, j]
            s = mu[i, j] * c
            if j > 0:
                s += wx[i, j - 1] * (c - x[i, j - 1])
            if j < w - 1:
                s += wx[i, j] * (c - x[i, j + 1])
            if i > 0:
                s += wy[i - 1, j] * (c - x[i - 1, j])
            if i < h - 1:
                s += wy[i, j] * (c - x[i + 1, j])
            out[i, j] = s


@njit(cache=True)
def inverse_diagonal(mu, wx, wy):
    """``1 / diag(A)``."""
    h, w = mu.shape
    out = np.empty((h, w), mu.dtype)
    for i in range(h):
        for j in range(w):
            d = mu[i, j]
            if j > 0:
                d += wx[i, j - 1]
            if j < w - 1:
                d += wx[i, j]
            if i > 0:
                d += wy[i - 1, j]
            if i < h - 1:
                d += wy[i, j]
            out[i, j] = 1.0 / d
    return out


@njit(cache=True)
def gauss_seidel_colour(x, b, wx, wy, dinv, colour):
    """Update the pixels of one colour of the red-black chequerboard, in place.

    A pixel's four neighbours all have the other colour, so no update within a sweep
    depends on another: the loop has no dependency chain, unlike a lexicographic sweep,
    whose every pixel waits for its left neighbour.  ``dinv`` is ``1 / diag(A)``.
    """
    h, w = x.shape
    for i in range(h):
        for j in range((i + colour) & 1, w, 2):
            s = b[i, j]
            if j > 0:
                s += wx[i, j - 1] * x[i, j - 1]
            if j < w - 1:
                s += wx[i, j] * x[i, j + 1]
            if i > 0:
                s += wy[i - 1, j] * x[i - 1, j]
            if i < h - 1:
                s += wy[i, j] * x[i + 1, j]
            x[i, j] = s * dinv[i, j]


def gauss_seidel(x, b, wx, wy, dinv, forward):
    """One red-black Gauss–Seidel sweep, in place: red then black, or black then red when
    ``forward`` is False, so a forward sweep before and a backward one after the coarse
    correction keep the V-cycle symmetric.

    At 1280 × 960 LIME's CG takes 59 iterations with it against 56 with lexicographic
    sweeps (tol 10⁻³), and each sweep costs about half as much (2.4 s against 3.5 s).
    """
    first = 0 if forward else 1
    gauss_seidel_colour(x, b, wx, wy, dinv, first)
    gauss_seidel_colour(x, b, wx, wy, dinv, 1 - first)


@njit(cache=True)
def restrict_difference(b, ax, coarse):
    """``coarse = Pᵀ (b − ax)``: the residual summed over each 2 × 2 aggregate."""
    h, w = b.shape
    coarse[...] = 0.0
    for i in range(h):
        for j in range(w):
            coarse[i >> 1, j >> 1] += b[i, j] - ax[i, j]


@njit(cache=True)
def interpolate_add(x, coarse, scale):
    """``x += scale · P coarse``: each pixel gets its aggregate's value."""
    h, w = x.shape
    for i in range(h):
        for j in range(w):
            x[i, j] += scale * coarse[i >> 1, j >> 1]


@njit(cache=True)
def coarsen(mu, wx, wy):
    """The Galerkin operator ``Pᵀ A P`` of 2 × 2 aggregation: (μ, wx, wy) one level down."""
    h, w = mu.shape
    hc, wc = (h + 1) // 2, (w + 1) // 2
    muc = np.zeros((hc, wc), mu.dtype)
    wxc = np.zeros((hc, wc), mu.dtype)
    wyc = np.zeros((hc, wc), mu.dtype)
    for i in range(h):
        for j in range(w):
            muc[i >> 1, j >> 1] += mu[i, j]
            if j & 1 and j < w - 1:            # the edge (i, j)–(i, j+1) joins two aggregates
                wxc[i >> 1, j >> 1] += wx[i, j]
            if i & 1 and i < h - 1:
                wyc[i >> 1, j >> 1] += wy[i, j]
    return muc, wxc, wyc


def _dense(mu, wx, wy) -> np.ndarray:
    """The (small) operator as a dense matrix, column by column."""
    h, w = mu.shape
    n = h * w
    a = np.empty((n, n))
    e = np.zeros((h, w))
    col = np.empty((h, w))
    for k in range(n):
        e.flat[k] = 1.0
        apply(e, mu, wx, wy, col)
        a[:, k] = col.ravel()
        e.flat[k] = 0.0
    return a


class AggregationMultigrid:
    """The hierarchy for one operator; :meth:`vcycle` applies the preconditioner.

    ``sweeps`` Gauss–Seidel sweeps are run before (forward) and after (backward) each
    coarse correction, and the correction is scaled by ``over`` (0 < over < 2 keeps the
    cycle positive definite).  Piecewise-constant interpolation undershoots smooth errors,
    and over-correcting by 1.5 with two sweeps took LIME's CG from 75 to 38 iterations at
    320 × 240 (tol 10⁻²).
    """

    def __init__(self, mu: np.ndarray, wx: np.ndarray, wy: np.ndarray, sweeps: int = 1,
                 over: float = 1.0):
        self.levels = [(mu, wx, wy)]
        while self.levels[-1][0].size > COARSEST:
            self.levels.append(coarsen(*self.levels[-1]))
        self.dinv = [inverse_diagonal(*lv) for lv in self.levels[:-1]]
        self.coarsest = np.linalg.inv(_dense(*self.levels[-1]))
        self.coarsest = 0.5 * (self.coarsest + self.coarsest.T)   # exactly symmetric
        self.sweeps = int(sweeps)
        self.over = float(over)
        self.x = [np.empty(lv[0].shape) for lv in self.levels]     # reused work arrays
        self.b = [np.empty(lv[0].shape) for lv in self.levels]
        self.ax = [np.empty(lv[0].shape) for lv in self.levels[:-1]]

    def vcycle(self, r: np.ndarray) -> np.ndarray:
        """``M⁻¹ r`` for an (H, W) residual; the result is a work array, copy to keep it."""
        self.b[0][...] = r
        return self._cycle(0)

    def _cycle(self, k: int) -> np.ndarray:
        b, x = self.b[k], self.x[k]
        if k == len(self.levels) - 1:
            x[...] = (self.coarsest @ b.ravel()).reshape(b.shape)
            return x
        mu, wx, wy = self.levels[k]
        dinv = self.dinv[k]
        x[...] = 0.0
        for _ in range(self.sweeps):
            gauss_seidel(x, b, wx, wy, dinv, True)
        apply(x, mu, wx, wy, self.ax[k])
        restrict_difference(b, self.ax[k], self.b[k + 1])
        interpolate_add(x, self._cycle(k + 1), self.over)
        for _ in range(self.sweeps):
            gauss_seidel(x, b, wx, wy, dinv, False)
        return x
