"""Dim-light versions of the disk stimuli (thesis chapter 5, 5.2.4, Fig. 5.12, Table 5.2).

The thesis darkens its synthetic translating and looming sequences with MATLAB's gamma
intensity correction, limiting the brightest output to 12..102 ("dim" and "very dim"), and
takes the ground-truth motion cues from the same motion under normal light.  Here the
mapping is ``peak * (L / 255) ** gamma`` (``imadjust(I, [0 1], [0 peak/255], gamma)``).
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


def _peak():
    return Field(
        102.0, gt=0, le=255,
        description="brightest output grey level, 0..255 (the thesis' dim and very dim sets "
                    "peak between 12 and 102)")


def _gamma():
    return Field(
        1.0, gt=0, le=20,
        description="exponent of the gamma curve (> 1 darkens mid-tones further)")


class DimLoomingParams(LoomingParams):
    """The looming disk seen in dim light: grey levels mapped to 0..peak by a gamma curve
    (thesis 5.2.4, Fig. 5.12)."""

    peak: float = _peak()
    gamma: float = _gamma()


class DimTranslatingParams(TranslatingParams):
    """The translating disk seen in dim light: grey levels mapped to 0..peak by a gamma curve
    (thesis 5.2.4, Fig. 5.12)."""

    peak: float = _peak()
    gamma: float = _gamma()


def render_dim_looming(params: DimLoomingParams, *, size, fps, seed):
    frames = render_looming(params, size=size, fps=fps, seed=seed)
    return dim_light(frames, params.peak, params.gamma)


def render_dim_translating(params: DimTranslatingParams, *, size, fps, seed):
    frames = render_translating(params, size=size, fps=fps, seed=seed)
    return dim_light(frames, params.peak, params.gamma)
