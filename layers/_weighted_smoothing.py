"""Sparse weighted least-squares solves shared by the LIME, BIMEF and Tanaka layers.

Each of these enhancers ends in the same linear system on the pixel grid,

    (Diag(μ) + λ (D_xᵀ Diag(w_x) D_x + D_yᵀ Diag(w_y) D_y)) x = Diag(μ) b + λ (D_xᵀ w_x g_x + D_yᵀ w_y g_y),

where D_x, D_y are forward differences with a zero gradient past the last column/row.
With μ = 1 and g = 0 it is the weighted smoothing of LIME's sped-up solver and of the
relative-total-variation smoothing that BIMEF borrows; with small μ and target gradients g
it is the screened Poisson integration of a gradient-domain method.  No library ships this
exact operator.  The matrix is symmetric positive definite, and :func:`solve` offers two ways:

* ``solver="cg"`` (the default): scipy's conjugate gradients, matrix-free, preconditioned by
  one V-cycle of the aggregation multigrid of :mod:`._multigrid`, from ``x₀ = b``, stopping
  when ``‖r‖ ≤ tol · ‖rhs‖``.  Memory is a few arrays of the image's size, so it runs at
  4000 × 3000.  A diagonal (Jacobi) preconditioner needed 2,548 iterations for LIME at
  1280 × 960 and tol 10⁻²; this one needs ~40–90 (benchmarks/enhancer_solvers.py).
* ``solver="direct"``: the matrix assembled with scipy.sparse and factorised by SuperLU,
  exact to rounding, but its fill-in grows faster than the pixel count (2.8 GB for LIME at
  1280 × 960).

With unit weights and a constant μ, :func:`screened_poisson` solves the system exactly by
the DCT instead.
"""

from __future__ import annotations

import math

import numpy as np

from loomgraph.model.extras import OptionalModule

FEATURE = "the LIME, BIMEF and Tanaka enhancers"
sp = OptionalModule("scipy.sparse", FEATURE)
sparse_linalg = OptionalModule("scipy.sparse.linalg", FEATURE)
fft = OptionalModule("scipy.fft", FEATURE)


def _difference(n: int) -> sp.csr_matrix:
    """(n × n) forward difference with the last row zero (no gradient past the border)."""
    if n == 1:
        return sp.csr_matrix((1, 1))
    main = -np.ones(n)
    main[-1] = 0.0
    upper = np.ones(n - 1)
    return sp.diags([main, upper], [0, 1], shape=(n, n), format="csr")


def gradients(image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Forward differences (∂x, ∂y) of a 2-D image, zero past the last column / row."""
    gx = np.zeros_like(image)
    gy = np.zeros_like(image)
    gx[:, :-1] = image[:, 1:] - image[:, :-1]
    gy[:-1, :] = image[1:, :] - image[:-1, :]
    return gx, gy


#: the ways :func:`solve` can solve the system; layers expose them as a ``solver`` [choice]
SOLVERS = ("cg", "direct")
#: CG's default relative residual; its effect on LOE is measured in benchmarks/RESULTS.md
TOLERANCE = 1e-3


def solve(b: np.ndarray, wx: np.ndarray, wy: np.ndarray, lam: float, *,
          mu: np.ndarray | float = 1.0, gx: np.ndarray | None = None,
          gy: np.ndarray | None = None, solver: str = "cg", tol: float = TOLERANCE,
          overwrite_weights: bool = False) -> np.ndarray:
    """Solve the system in the module docstring for an (H, W) image; returns (H, W) float64.

    ``solver`` is ``"cg"`` (multigrid-preconditioned CG to relative residual ``tol``) or
    ``"direct"`` (SuperLU); see the module docstring.  ``overwrite_weights`` lets CG scale
    float64 ``wx``, ``wy`` in place, two image-sized arrays fewer.
    """
    if solver not in SOLVERS:
        raise ValueError(f"solver {solver!r}: give one of {', '.join(SOLVERS)}")
    if not 0.0 < tol < 1.0:
        raise ValueError(f"tol {tol!r}: give a relative residual between 0 and 1")
    if solver == "cg":
        return _solve_cg(b, wx, wy, lam, mu, gx, gy, tol, overwrite_weights)
    return _solve_direct(b, wx, wy, lam, mu, gx, gy)


def solve_scratch_bytes(pixels: int, solver: str = "cg") -> int:
    """The most bytes :func:`solve` holds at once for an image of ``pixels`` pixels, beyond
    ``b`` and weights it may overwrite: what the enhancers declare to the memory budget.

    * ``cg``: 14 float64 arrays of the image's size (112 bytes a pixel): μ broadcast to the
      grid, the product buffer, ``x₀``; CG's ``r``, ``p`` and one update temporary (scipy
      may copy the right-hand side: one more); the multigrid's ``1/diag``, its two work
      arrays and the residual at the fine level, and its coarse levels (μ, w_x, w_y and the
      same four arrays at a third of the fine level's size in all).  LIME at 1500 × 2000
      peaks at 131 bytes a pixel, these and its own 24 (tracemalloc).
    * ``direct``: SuperLU's factors, whose fill-in grows as ``n log n`` on a grid: 80 ·
      log₂ n bytes a pixel, against 72 · log₂ n measured (peak RSS) for LIME at 320 × 240
      to 1280 × 960.
    """
    n = max(int(pixels), 1)
    if solver == "direct":
        return int(80 * n * math.log2(max(n, 2)))
    return 112 * n


def _scaled(weights: np.ndarray, lam: float, in_place: bool) -> np.ndarray:
    if in_place and isinstance(weights, np.ndarray) and weights.dtype == np.float64 and \
            weights.flags.c_contiguous and weights.flags.writeable:
        weights *= lam
        return weights
    return np.multiply(weights, lam, dtype=np.float64)


def _solve_cg(b, wx, wy, lam, mu, gx, gy, tol, overwrite_weights) -> np.ndarray:
    from ._multigrid import AggregationMultigrid, apply
    h, w = b.shape
    n = h * w
    b = np.asarray(b, np.float64)
    mu_a = np.ascontiguousarray(np.broadcast_to(np.asarray(mu, np.float64), (h, w)))
    lwx = _scaled(wx, lam, overwrite_weights)
    lwx[:, -1] = 0.0                    # no edge past the last column / row
    lwy = _scaled(wy, lam, overwrite_weights)
    lwy[-1, :] = 0.0
    rhs = b if np.ndim(mu) == 0 and mu == 1.0 else mu_a * b
    if gx is not None or gy is not None:
        zero = np.zeros((h, w))
        rhs = rhs + divergence(lwx * (zero if gx is None else gx), lwy * (zero if gy is None else gy))
    preconditioner = AggregationMultigrid(mu_a, lwx, lwy, sweeps=2, over=1.5)
    product = np.empty((h, w))

    def matvec(v):
        apply(v.reshape(h, w), mu_a, lwx, lwy, product)
        return product.ravel()

    op = sparse_linalg.LinearOperator((n, n), matvec=matvec, dtype=np.float64)
    m = sparse_linalg.LinearOperator(
        (n, n), matvec=lambda v: preconditioner.vcycle(v.reshape(h, w)).ravel(), dtype=np.float64)
    x, info = sparse_linalg.cg(op, rhs.ravel(), x0=np.array(b, np.float64).ravel(), rtol=tol,
                               M=m, maxiter=1000)
    return x.reshape(h, w)


def _solve_direct(b, wx, wy, lam, mu, gx, gy) -> np.ndarray:
    h, w = b.shape
    n = h * w
    # Row-major flattening: x changes fastest, so D_x acts within a row and D_y across rows.
    dx = sp.kron(sp.identity(h, format="csr"), _difference(w), format="csr")
    dy = sp.kron(_difference(h), sp.identity(w, format="csr"), format="csr")
    wx_d = sp.diags(np.ravel(wx).astype(np.float64))
    wy_d = sp.diags(np.ravel(wy).astype(np.float64))
    mu_v = np.broadcast_to(np.asarray(mu, np.float64), (h, w)).ravel()
    a = sp.diags(mu_v) + lam * (dx.T @ wx_d @ dx + dy.T @ wy_d @ dy)
    rhs = mu_v * np.ravel(b).astype(np.float64)
    if gx is not None:
        rhs = rhs + lam * (dx.T @ (np.ravel(wx) * np.ravel(gx)))
    if gy is not None:
        rhs = rhs + lam * (dy.T @ (np.ravel(wy) * np.ravel(gy)))
    if n == 1:
        return (rhs / a.diagonal()).reshape(h, w)
    # the matrix is symmetric positive definite: a minimum-degree ordering of AᵀA + A
    # roughly halves SuperLU's fill-in compared with the default COLAMD
    lu = sparse_linalg.splu(a.tocsc(), permc_spec="MMD_AT_PLUS_A", options={"SymmetricMode": True})
    return lu.solve(rhs).reshape(h, w)


def divergence(gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    """``D_xᵀ g_x + D_yᵀ g_y`` (minus the divergence) for the forward differences above."""
    out = np.zeros_like(gx)
    out[:, :-1] -= gx[:, :-1]
    out[:, 1:] += gx[:, :-1]
    out[:-1, :] -= gy[:-1, :]
    out[1:, :] += gy[:-1, :]
    return out


def screened_poisson(rhs: np.ndarray, c: float) -> np.ndarray:
    """Solve ``(D_xᵀ D_x + D_yᵀ D_y + c) x = rhs`` exactly with the DCT-II.

    With unit weights DᵀD is the Neumann Laplacian, which the DCT-II diagonalises with
    eigenvalues ``(2 − 2 cos(π k / W)) + (2 − 2 cos(π l / H))``; O(N log N) at any size.
    """
    h, w = rhs.shape
    eig = (2 - 2 * np.cos(np.pi * np.arange(h) / h))[:, None] + \
          (2 - 2 * np.cos(np.pi * np.arange(w) / w))[None, :]
    return fft.idctn(fft.dctn(rhs, norm="ortho") / (eig + c), norm="ortho")
