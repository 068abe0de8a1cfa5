"""Horn–Schunck optical flow (thesis eq. 2.1–2.3, ref. [83]; the flow of OF-E, MODELS.md §8)."""

from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import field_validator

from loomgraph import Layer, LayerParams, Port, param

MIN_ALPHA = float(np.sqrt(np.finfo(np.float32).tiny)) * 1.001


@njit(cache=True, nogil=True)
def _at(img, y, x):
    """img(y, x) with the border replicated."""
    h, w = img.shape
    y = 0 if y < 0 else (h - 1 if y >= h else y)
    x = 0 if x < 0 else (w - 1 if x >= w else x)
    return img[y, x]


@njit(cache=True, nogil=True)
def _neighbour_mean(f, out):
    """Horn & Schunck's local average: 1/6 of the 4 sides plus 1/12 of the 4 corners."""
    h, w = f.shape
    for y in range(h):
        for x in range(w):
            sides = _at(f, y - 1, x) + _at(f, y + 1, x) + _at(f, y, x - 1) + _at(f, y, x + 1)
            corners = (_at(f, y - 1, x - 1) + _at(f, y - 1, x + 1) + _at(f, y + 1, x - 1)
                       + _at(f, y + 1, x + 1))
            out[y, x] = sides / np.float32(6.0) + corners / np.float32(12.0)


@njit(cache=True, nogil=True)
def horn_schunck_kernel(luminance, previous, u, v, alpha, iterations, scale):
    h, w = luminance.shape
    ex = np.empty((h, w), np.float32)
    ey = np.empty((h, w), np.float32)
    et = np.empty((h, w), np.float32)
    # Derivatives over the 2×2×2 cube of the two frames (Horn & Schunck 1981, §7):
    # each one averages four first differences, so it is centred between pixels and frames.
    for y in range(h):
        for x in range(w):
            a0 = _at(previous, y, x) * scale
            b0 = _at(previous, y, x + 1) * scale
            c0 = _at(previous, y + 1, x) * scale
            d0 = _at(previous, y + 1, x + 1) * scale
            a1 = _at(luminance, y, x) * scale
            b1 = _at(luminance, y, x + 1) * scale
            c1 = _at(luminance, y + 1, x) * scale
            d1 = _at(luminance, y + 1, x + 1) * scale
            ex[y, x] = np.float32(0.25) * ((b0 - a0) + (d0 - c0) + (b1 - a1) + (d1 - c1))
            ey[y, x] = np.float32(0.25) * ((c0 - a0) + (d0 - b0) + (c1 - a1) + (d1 - b1))
            et[y, x] = np.float32(0.25) * ((a1 - a0) + (b1 - b0) + (c1 - c0) + (d1 - d0))
    u_bar = np.empty((h, w), np.float32)
    v_bar = np.empty((h, w), np.float32)
    for y in range(h):
        for x in range(w):
            u[y, x] = np.float32(0.0)
            v[y, x] = np.float32(0.0)
    a2 = np.float32(alpha * alpha)
    for _ in range(iterations):
        _neighbour_mean(u, u_bar)
        _neighbour_mean(v, v_bar)
        for y in range(h):
            for x in range(w):
                gx = ex[y, x]
                gy = ey[y, x]
                r = (gx * u_bar[y, x] + gy * v_bar[y, x] + et[y, x]) / (a2 + gx * gx + gy * gy)
                u[y, x] = u_bar[y, x] - gx * r
                v[y, x] = v_bar[y, x] - gy * r


class HornSchunck(Layer):
    """Horn–Schunck optical flow between the previous and the current frame (thesis 2.1–2.3).

    Brightness constancy ``E_x u + E_y v + E_t = 0`` (2.3) plus the smoothness term
    ``α² (|∇u|² + |∇v|²)``, solved by Horn & Schunck's iteration (ref. [83])
    ``u ← ū − E_x (E_x ū + E_y v̄ + E_t) / (α² + E_x² + E_y²)`` (and v alike), where ū, v̄
    are the 1/6–1/12 neighbourhood means and the derivatives average the 2×2×2 cube of
    both frames.  The flow starts from zero every frame, as MATLAB's ``opticalFlowHS``
    with its default ``VelocityDifference`` does.  Grey levels are multiplied by ``scale``
    first (1/255: intensities in 0..1, MATLAB's ``im2single``), so ``alpha`` is in those
    units.  The flow (u, v) is in pixels per frame, positive right and down.  Written with
    Numba because OpenCV has no Horn–Schunck flow.  Feed ``previous`` by a delay edge:
    ``previous: {from: luminance, delay: 1}``.
    """

    name = "horn_schunck"
    inputs = {"luminance": Port("frame", "the current frame L(t)"),
              "previous": Port("frame", "the previous frame L(t − 1) (a delay-1 edge)")}
    outputs = {"u": Port("frame", "horizontal flow, px/frame"),
               "v": Port("frame", "vertical flow, px/frame")}

    class Params(LayerParams):
        alpha: float = param(0.1, gt=0, choice=True,
                             doc="smoothness weight α, in the units of the scaled intensities "
                                 "[choice: 0.1 on 0..1 intensities]")
        iterations: int = param(100, ge=1, le=100000, choice=True,
                                doc="Horn–Schunck iterations per frame [choice: 100]")
        scale: float = param(1.0 / 255.0, gt=0, doc="factor applied to the grey levels first")

        @field_validator("alpha")
        @classmethod
        def _float32_alpha(cls, value: float) -> float:
            # α² is formed in float32: below this it is 0, and a flat image then divides 0 by 0
            # (fuzzing found α = 1e-31)
            if value < MIN_ALPHA:
                raise ValueError(f"alpha must be at least {MIN_ALPHA:.3g} (α² must be a normal "
                                 f"float32), got {value:g}")
            return value

    @staticmethod
    def constants(params, context):
        return (np.float32(params.alpha), int(params.iterations), np.float32(params.scale))

    kernel = horn_schunck_kernel
