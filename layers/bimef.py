"""BIMEF: bio-inspired multi-exposure fusion (Ying, Li & Gao 2017; thesis ref. [172], §4.2.1)."""

from __future__ import annotations

from typing import Literal

import cv2
import numpy as np

from loomgraph import Layer, LayerParams, Port, param
from loomgraph.model.extras import require

from ._weighted_smoothing import SOLVERS, TOLERANCE, gradients, solve, solve_scratch_bytes


def brightness_transfer(p: np.ndarray, k: float, a: float, b: float) -> np.ndarray:
    """The camera response model's BTF ``g(P, k) = e^{b (1 − k^a)} · P^{k^a}``."""
    gamma = k ** a
    return np.exp(b * (1.0 - gamma)) * np.power(np.maximum(p, 0.0), gamma)


def brightness_transfer_in_place(p: np.ndarray, k: float, a: float, b: float) -> np.ndarray:
    """:func:`brightness_transfer` into ``p`` itself (float64), without temporaries."""
    gamma = k ** a
    np.maximum(p, 0.0, out=p)
    np.power(p, gamma, out=p)
    p *= np.exp(b * (1.0 - gamma))
    return p


def image_entropy(values: np.ndarray) -> float:
    """Shannon entropy (bits) of values in 0..1 quantised to 256 levels (MATLAB ``entropy``)."""
    q = np.clip(np.rint(np.asarray(values) * 255.0), 0, 255).astype(np.int64)
    counts = np.bincount(q.ravel(), minlength=256).astype(np.float64)
    p = counts[counts > 0] / counts.sum()
    return float(-(p * np.log2(p)).sum())


def texture_smooth(t_b: np.ndarray, lam: float, window: int, sharpness: float,
                   solver: str = "cg", tol: float = TOLERANCE) -> np.ndarray:
    """Edge-preserving smoothing of the illumination with relative-total-variation weights
    ``W_d = 1 / (|box_window ∗ ∂_d t| · |∂_d t| + sharpness)`` and ``(I + λ L_W) t = t_b``."""
    gx, gy = gradients(t_b)
    box_x = cv2.blur(gx, (window, 1), borderType=cv2.BORDER_REFLECT)
    box_y = cv2.blur(gy, (1, window), borderType=cv2.BORDER_REFLECT)
    wx = 1.0 / (np.abs(box_x * window) * np.abs(gx) + sharpness)
    wy = 1.0 / (np.abs(box_y * window) * np.abs(gy) + sharpness)
    return solve(t_b, wx, wy, lam, solver=solver, tol=tol)


def bimef_enhance(rgb: np.ndarray, *, mu: float, a: float, b: float, lam: float, window: int,
                  sharpness: float, dark: float, k_max: float, solver: str = "cg",
                  tol: float = TOLERANCE) -> tuple[np.ndarray, float]:
    """Enhance a 0..255 RGB image; returns (enhanced RGB 0..255, the chosen exposure ratio k)."""
    image = np.asarray(rgb, np.float64) / 255.0
    h, w = image.shape[:2]
    # scene illumination: max over channels, smoothed at half resolution
    t_b = image.max(axis=2)
    hh, hw = max(1, h // 2), max(1, w // 2)
    small = cv2.resize(t_b, (hw, hh), interpolation=cv2.INTER_AREA)
    t = cv2.resize(texture_smooth(small, lam, window, sharpness, solver, tol), (w, h),
                   interpolation=cv2.INTER_LINEAR)
    t = np.clip(t, 0.0, 1.0)
    # exposure ratio: maximise the entropy of the brightened dark pixels (geometric mean of RGB)
    y = np.cbrt(np.prod(np.maximum(cv2.resize(image, (50, 50), interpolation=cv2.INTER_AREA), 0),
                        axis=2))
    is_dark = cv2.resize(t, (50, 50), interpolation=cv2.INTER_AREA) < dark
    if is_dark.any():
        y_dark = y[is_dark]
        minimize_scalar = require("scipy.optimize", "the BIMEF enhancer").minimize_scalar
        k = float(minimize_scalar(lambda kk: -image_entropy(brightness_transfer(y_dark, kk, a, b)),
                                  bounds=(1.0, k_max), method="bounded").x)
        exposed = brightness_transfer_in_place(image.copy(), k, a, b)
        np.minimum(exposed, 1.0, out=exposed)
    else:
        k, exposed = 1.0, image.copy()
    # W = T^μ; fused = image · W + exposed · (1 − W), computed in place (the same numbers):
    # at 4000 × 3000 each float64 colour temporary is 288 MB
    weight = (t ** mu)[..., None]
    image *= weight
    exposed *= 1.0 - weight
    image += exposed
    del exposed
    np.clip(image, 0.0, 1.0, out=image)
    image *= 255.0
    return image.astype(np.float32), k


def bimef_kernel(rgb, enhanced, mu, a, b, lam, window, sharpness, dark, k_max, solver, tol):
    enhanced[...] = bimef_enhance(rgb, mu=mu, a=a, b=b, lam=lam, window=window,
                                  sharpness=sharpness, dark=dark, k_max=k_max, solver=solver,
                                  tol=tol)[0]


class Bimef(Layer):
    """BIMEF low-light enhancement (Ying, Li & Gao 2017, arXiv:1711.00591; thesis §4.2.1).

    Two "exposures" are fused.  The scene illumination ``T`` is ``max_c I^c`` smoothed,
    at half resolution, by relative-total-variation weights (``λ = 0.5``, box window 5,
    sharpness 0.001) and a sparse solve (multigrid-preconditioned CG to relative residual
    ``tol``, or SuperLU with ``solver: direct``).  The synthetic exposure is
    ``J = g(I, k) = e^{b(1−k^a)} I^{k^a}``, the camera response model with
    ``a = −0.3293, b = 1.1258``.  Its ratio ``k ∈ [1, 7]`` maximises the entropy of the
    brightened geometric-mean luminance of the dark pixels (T < 0.5, on a 50 × 50
    thumbnail).  The result is ``I · W + J · (1 − W)`` with ``W = T^μ`` and ``μ = 0.5``.
    A library-calling (plain Python) kernel.
    """

    name = "bimef"
    inputs = {"rgb": Port("rgb", "colour image, 0..255")}
    outputs = {"enhanced": Port("rgb", "enhanced colour image, 0..255")}

    class Params(LayerParams):
        mu: float = param(0.5, gt=0, doc="μ of the fusion weight W = T^μ")
        a: float = param(-0.3293, doc="camera response parameter a")
        b: float = param(1.1258, doc="camera response parameter b")
        lam: float = param(0.5, gt=0, doc="λ of the illumination smoothing")
        window: int = param(5, ge=1, le=101, unit="px", doc="box window of the texture weights")
        sharpness: float = param(1e-3, gt=0, doc="ε of the texture weights")
        dark: float = param(0.5, gt=0, le=1, doc="illumination below which a pixel is dark")
        k_max: float = param(7.0, gt=1, doc="largest exposure ratio searched")
        solver: Literal[SOLVERS] = param(
            "cg", choice=True, doc="cg (multigrid-preconditioned CG) or direct (SuperLU) "
                                   "[choice: cg; LOE within 2 % of direct, benchmarks/RESULTS.md]")
        tol: float = param(TOLERANCE, gt=0, lt=1, choice=True,
                           doc="CG's relative residual [choice: 1e-3]")

    @staticmethod
    def constants(params, context):
        return (float(params.mu), float(params.a), float(params.b), float(params.lam),
                int(params.window), float(params.sharpness), float(params.dark),
                float(params.k_max), params.solver, float(params.tol))

    @classmethod
    def scratch_bytes(cls, params, context):
        # the larger of two moments, in bytes a pixel of the full image:
        # * the fusion: the float64 colour image and the exposure (24 + 24), the illumination
        #   max, its smoothed map, W and 1 − W (4 × 8), and 16 for OpenCV's resizing buffers
        #   and the allocator (1500 × 2000 peaks at 89 bytes a pixel of RSS);
        # * the smoothing at half resolution (a quarter of the pixels): the colour image and
        #   the illumination max (24 + 8), the gradients, box sums and weights (6 × 8 / 4)
        #   and the solver's arrays for the quarter-size image
        n = context.n_cell
        quarter = max(1, context.height // 2) * max(1, context.width // 2)
        smoothing = 32 * n + 48 * quarter + solve_scratch_bytes(quarter, params.solver)
        return max(96 * n, smoothing)

    kernel = bimef_kernel
