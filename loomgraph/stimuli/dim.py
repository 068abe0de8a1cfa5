"""Dim-light versions of the disk stimuli (thesis chapter 5, 5.2.4, Fig. 5.12, Table 5.2).

The thesis darkens its synthetic translating and looming sequences with MATLAB's gamma
intensity correction, limiting the brightest output to 12..102 ("dim" and "very dim"), and
takes the ground-truth motion cues from the same motion under normal light.  Here the
mapping is ``peak * (L / 255) ** gamma`` (``imadjust(I, [0 1], [0 peak/255], gamma)``).

With ``photons`` set, the darkened frames are then recorded by the camera model of
:mod:`loomgraph.stimuli.camera` (Poisson shot noise with ``photons`` photo-electrons at the
peak, Gaussian read noise, 8-bit quantisation), drawn from the stimulus seed.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from .looming import LoomingParams, render_looming
from .translating import TranslatingParams, render_translating


def dim_light(frames: np.ndarray, peak: float, gamma: float = 1.0) -> np.ndarray:
    """Map grey levels 0..255 to 0..peak through a gamma curve: peak * (L / 255) ** gamma."""
    if not (0 < peak <= 255) or not (gamma > 0):
        raise ValueError(f"need 0 < peak <= 255 and gamma > 0, got peak={peak!r}, "
                         f"gamma={gamma!r}")
    frames = np.clip(np.asarray(frames, dtype=np.float32), 0.0, 255.0)
    out = np.float32(peak) * (frames / np.float32(255.0)) ** np.float32(gamma)
    return np.ascontiguousarray(out, dtype=np.float32)


def fade_light(frames: np.ndarray, start_peak: float = 255.0, end_peak: float = 12.0,
               gamma: float = 1.0) -> np.ndarray:
    """Dusk: darken frame t with the gamma curve to a peak that moves linearly from
    ``start_peak`` (first frame) to ``end_peak`` (last frame) — a day clip fading into night."""
    frames = np.asarray(frames, dtype=np.float32)
    peaks = np.linspace(start_peak, end_peak, len(frames))
    return np.ascontiguousarray(np.stack([dim_light(f, p, gamma) for f, p in zip(frames, peaks)]),
                                dtype=np.float32)


def _peak():
    return Field(
        102.0, gt=0, le=255,
        description="brightest output grey level, 0..255 (the thesis' dim and very dim sets "
                    "peak between 12 and 102)")


def _gamma():
    return Field(
        1.0, gt=0, le=20,
        description="exponent of the gamma curve (> 1 darkens mid-tones further)")


def _photons():
    return Field(
        None, gt=0, le=1e9,
        description="camera model: mean photo-electrons at the peak grey level (shot noise, "
                    "SNR about sqrt(photons)); none = no camera noise")


def _read_noise():
    return Field(
        1.0, ge=0, le=1e6,
        description="camera model: standard deviation of the Gaussian read noise, in "
                    "electrons (used when photons is set)")


def _record(frames, params, seed):
    if params.photons is None:
        return frames
    from .camera import camera
    return camera(frames, photons=params.photons, read_noise=params.read_noise,
                  white=params.peak, seed=seed)


class DimLoomingParams(LoomingParams):
    """The looming disk seen in dim light: grey levels mapped to 0..peak by a gamma curve
    (thesis 5.2.4, Fig. 5.12)."""

    peak: float = _peak()
    gamma: float = _gamma()
    photons: float | None = _photons()
    read_noise: float = _read_noise()


class DimTranslatingParams(TranslatingParams):
    """The translating disk seen in dim light: grey levels mapped to 0..peak by a gamma curve
    (thesis 5.2.4, Fig. 5.12)."""

    peak: float = _peak()
    gamma: float = _gamma()
    photons: float | None = _photons()
    read_noise: float = _read_noise()


def render_dim_looming(params: DimLoomingParams, *, size, fps, seed):
    frames = render_looming(params, size=size, fps=fps, seed=seed)
    return _record(dim_light(frames, params.peak, params.gamma), params, seed)


def render_dim_translating(params: DimTranslatingParams, *, size, fps, seed):
    frames = render_translating(params, size=size, fps=fps, seed=seed)
    return _record(dim_light(frames, params.peak, params.gamma), params, seed)
