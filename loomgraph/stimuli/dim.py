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

from pydantic import Field

from .camera import darken_and_record
from .gamma import dim_light, fade_light  # noqa: F401  (part of this module's interface)
from .looming import LoomingParams, render_looming
from .translating import TranslatingParams, render_translating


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


def _darken(frames, params, seed):
    return darken_and_record(frames, peak=params.peak, gamma=params.gamma, photons=params.photons,
                             read_noise=params.read_noise, seed=seed)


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
    return _darken(frames, params, seed)


def render_dim_translating(params: DimTranslatingParams, *, size, fps, seed):
    frames = render_translating(params, size=size, fps=fps, seed=seed)
    return _darken(frames, params, seed)
