"""LIME: low-light enhancement by illumination-map estimation (Guo, Li & Ling 2017; thesis §4.2.1)."""

from __future__ import annotations

from typing import Literal

import cv2
import numpy as np

from loomgraph import Layer, LayerParams, Port, param

from ._weighted_smoothing import SOLVERS, TOLERANCE, gradients, solve, solve_scratch_bytes


def structure_weights(t_hat: np.ndarray, strategy: str, sigma: float,
                      eps: float) -> tuple[np.ndarray, np.ndarray]:
    """LIME's weights W_d (the paper's strategies I–III): 'ones', 'inverse' or 'gaussian' (strategy III)."""
    gx, gy = gradients(t_hat)
    if strategy == "ones":
        return np.ones_like(gx), np.ones_like(gy)
    if strategy == "inverse":
        return 1.0 / (np.abs(gx) + eps), 1.0 / (np.abs(gy) + eps)
    # III: W_d(x) = Σ_y G_σ(x, y) / (|Σ_y G_σ(x, y) ∇_d T̂(y)| + ε); the Gaussian sums to 1
    blur = lambda g: cv2.GaussianBlur(g, (0, 0), sigma, borderType=cv2.BORDER_REFLECT)
    return 1.0 / (np.abs(blur(gx)) + eps), 1.0 / (np.abs(blur(gy)) + eps)


def lime_enhance(rgb: np.ndarray, *, lam: float, sigma: float, gamma: float, strategy: str,
                 eps: float, solver: str = "cg",
                 tol: float = TOLERANCE) -> tuple[np.ndarray, np.ndarray]:
    """Enhance a 0..255 RGB image; returns (enhanced RGB 0..255, refined illumination T).

    Written to hold few image-sized arrays at once (4000 × 3000 in under 2 GB): the weights
    are divided in place and handed to the solver to overwrite, the colour image is made
    float only for the final division.
    """
    t_hat = np.asarray(rgb).max(axis=2).astype(np.float64) / 255.0  # T̂ = max_c L^c
    wx, wy = structure_weights(t_hat, strategy, sigma, eps)
    gx, gy = gradients(t_hat)
    wx /= np.abs(gx) + eps
    wy /= np.abs(gy) + eps
    del gx, gy
    # the sped-up solver: (I + α Σ_d D_dᵀ Diag(W_d / (|∇_d T̂| + ε)) D_d) t = t̂
    t = solve(t_hat, wx, wy, lam, solver=solver, tol=tol, overwrite_weights=True)
    del wx, wy
    t = np.clip(t, eps, 1.0) ** gamma                               # gamma correction of T
    out = np.asarray(rgb, np.float64) / 255.0
    out /= t[..., None]                                             # R = L / T (Retinex)
    np.clip(out, 0.0, 1.0, out=out)
    out *= 255.0
    return out.astype(np.float32), t


def lime_kernel(rgb, enhanced, lam, sigma, gamma, strategy, eps, solver, tol):
    enhanced[...] = lime_enhance(rgb, lam=lam, sigma=sigma, gamma=gamma, strategy=strategy,
                                 eps=eps, solver=solver, tol=tol)[0]


class Lime(Layer):
    """LIME low-light enhancement (Guo, Li & Ling, IEEE TIP 2017; thesis ref. [20], §4.2.1).

    Initial illumination ``T̂(x) = max_c L^c(x)``; refined by the sped-up solver
    ``min_T ‖T̂ − T‖² + λ Σ_x Σ_{d∈{h,v}} W_d(x) (∇_d T(x))² / (|∇_d T̂(x)| + ε)``, i.e. the
    sparse system ``(I + λ Σ_d D_dᵀ Diag(W_d / (|∇_d T̂| + ε)) D_d) t = t̂``, solved by
    multigrid-preconditioned CG to relative residual ``tol`` (``solver: direct``: SuperLU,
    the authors' exact solve, which needs 2.8 GB at 1280 × 960);
    the weights ``W_d`` follow ``strategy`` (default III: Gaussian-weighted gradients,
    σ = 2).  Then ``T ← T^γ`` and ``R = L / T`` per channel, clipped to 0..255.  λ = 0.15,
    σ = 2, γ = 0.8 as the authors' code.  Their optional BM3D denoising step is not part of
    the comparison and is left out.  A library-calling (plain Python) kernel.
    """

    name = "lime"
    inputs = {"rgb": Port("rgb", "colour image, 0..255")}
    outputs = {"enhanced": Port("rgb", "enhanced colour image, 0..255")}

    class Params(LayerParams):
        lam: float = param(0.15, gt=0, doc="λ (α in the paper), weight of the structure term")
        sigma: float = param(2.0, gt=0, unit="px", doc="σ of strategy III's Gaussian")
        gamma: float = param(0.8, gt=0, doc="γ of the illumination's gamma correction")
        strategy: Literal["gaussian", "inverse", "ones"] = param(
            "gaussian", choice=True, doc="weight strategy: gaussian (III), inverse (II), ones (I)")
        eps: float = param(1e-3, gt=0, choice=True, doc="ε in the weights [choice: 1e-3]")
        solver: Literal[SOLVERS] = param(
            "cg", choice=True, doc="cg (multigrid-preconditioned CG) or direct (SuperLU) "
                                   "[choice: cg; LOE within 2 % of direct, benchmarks/RESULTS.md]")
        tol: float = param(TOLERANCE, gt=0, lt=1, choice=True,
                           doc="CG's relative residual [choice: 1e-3]")

    @staticmethod
    def constants(params, context):
        return (float(params.lam), float(params.sigma), float(params.gamma), params.strategy,
                float(params.eps), params.solver, float(params.tol))

    @classmethod
    def scratch_bytes(cls, params, context):
        # during the solve, the most at once: T̂ and the two weights (3 × 8 bytes a pixel,
        # the weights overwritten by the solver) and the solver's own arrays
        n = context.n_cell
        return 24 * n + solve_scratch_bytes(n, params.solver)

    kernel = lime_kernel
