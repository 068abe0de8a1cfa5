"""Uniform image noise (thesis 3.2.3, eq. 3.31, Fig. 3.9).

The thesis tests its denoising (D) layer on a looming sequence contaminated as
L_noise(x, y, t) = L(x, y, t) + k * rand, rand ~ U(0, 1) drawn independently for every
pixel and frame, with k = 0, 10, ..., 50.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from .looming import LoomingParams, render_looming


NOISE_MODES = ("pixel", "frame", "static")


def add_uniform_noise(frames: np.ndarray, k: float, seed: int = 0, *,
                      clip: bool = True, mode: str = "pixel") -> np.ndarray:
    """Return ``frames + k * U(0, 1)`` (thesis eq. 3.31) as a new float32 array.

    [choice] ``mode`` says what one draw of U(0, 1) covers.  The thesis says "the
    function rand generates a single uniformly distributed random value", which
    reads either as per pixel or, literally, as one value per frame:

    * ``pixel`` (default): independent for every pixel and frame;
    * ``frame``: one value per frame, added to every pixel (a global flicker);
    * ``static``: one value per pixel, the same in every frame.

    The noise is reproducible for a seed.  With
    ``clip`` (the default) the result is clipped to 0..255, as 8-bit image arithmetic does;
    note that this removes the noise wherever L + k exceeds 255 (for example on a white
    background), and there the mean rises by less than k / 2.
    """
    frames = np.asarray(frames, dtype=np.float32)
    if not np.isfinite(k) or k < 0:
        raise ValueError(f"noise level k must be a finite number >= 0, got {k!r}")
    if mode not in NOISE_MODES:
        raise ValueError(f"noise mode must be one of {NOISE_MODES}, got {mode!r}")
    rng = np.random.default_rng(seed)
    shape = {"pixel": frames.shape, "frame": frames.shape[:1] + (1,) * (frames.ndim - 1),
             "static": (1,) + frames.shape[1:]}[mode]
    noisy = frames + np.float32(k) * rng.random(shape, dtype=np.float32)
    if clip:
        np.clip(noisy, 0.0, 255.0, out=noisy)
    return np.ascontiguousarray(noisy, dtype=np.float32)


class NoisyLoomingParams(LoomingParams):
    """The looming disk plus uniform noise L + k * U(0, 1), clipped to 0..255 (thesis eq. 3.31,
    Fig. 3.9).

    The background defaults to 191 rather than 255 so that the noise stays visible on it: on
    a white background the clip at 255 would erase it.  The noise is drawn from the seed.
    """

    k: float = Field(
        20.0, ge=0, le=255,
        description="noise level: the maximum grey level added (thesis uses 0..50 in steps "
                    "of 10)")
    noise_mode: Literal["pixel", "frame", "static"] = Field(
        "pixel",
        description="[choice] what one draw of U(0, 1) covers: every pixel and frame "
                    "('pixel'), one value per frame ('frame', the literal reading of the "
                    "thesis' 'a single uniformly distributed random value'), or one value per "
                    "pixel, fixed over time ('static')")
    background_lum: float = Field(
        191.0, ge=0, le=255,
        description="grey level of the uniform background, 0..255 (191 keeps L + k below "
                    "255 for k <= 64)")


def render_noisy_looming(params: NoisyLoomingParams, *, size, fps, seed):
    frames = render_looming(params, size=size, fps=fps, seed=seed)
    return add_uniform_noise(frames, params.k, seed, mode=params.noise_mode)
