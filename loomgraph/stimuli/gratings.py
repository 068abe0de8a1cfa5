"""Drifting sinusoidal gratings (thesis 3.2.4 (1), Fig. 3.10).

The thesis sweeps the temporal frequency at a spatial frequency of "20 cycles" and the
spatial frequency at 10 Hz; the LGMD1 model must stay silent for all of them.  The spatial
frequency is therefore given in cycles per image width: the period is W / spatial_frequency
px, measured along the direction of drift, whatever the orientation.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field, model_validator

from ._params import StimulusParams, StimulusProblem, duration_frames
from ._render import allocate


class GratingParams(StimulusParams):
    """A full-field sinusoidal grating drifting at constant speed (thesis 3.2.4, Fig. 3.10).

    L(x, y, t) = mean_lum * (1 + contrast * sin(2 pi (f * s - temporal_frequency * t) +
    phase)), where s is the distance in px along the drift direction from the frame centre,
    f = spatial_frequency / W cycles/px and t is in s.  Pixels are point-sampled at their
    centres, so the contrast is exact; frequencies must stay below the Nyquist limits
    (spatial_frequency < W/2 cycles, temporal_frequency < fps/2).
    """

    spatial_frequency: float = Field(
        20.0, gt=0, le=100_000,
        description="cycles per image width (period = W / spatial_frequency px along the "
                    "drift direction)")
    temporal_frequency: float = Field(
        10.0, ge=0, le=100_000,
        description="cycles passing a point per second, in Hz (0 = static grating)")
    contrast: float = Field(
        1.0, ge=0, le=1,
        description="Michelson contrast (Lmax - Lmin) / (Lmax + Lmin), 0..1")
    mean_lum: float = Field(
        127.5, ge=0, le=255,
        description="mean grey level, 0..255; mean_lum * (1 + contrast) must not exceed 255")
    orientation: float = Field(
        0.0, ge=-360, le=360,
        description="drift direction in degrees counter-clockwise from rightwards; the bars "
                    "lie perpendicular to it (0 = vertical bars drifting right)")
    phase: float = Field(
        0.0, ge=-360, le=360, description="phase at the frame centre at t = 0, in degrees")
    duration: float = Field(
        1.0, gt=0, le=3600, description="length of the stimulus, in s (used when frames is "
                                        "none)")
    frames: int | None = Field(
        None, ge=1, le=1_000_000, description="number of frames; none = round(fps * duration)")

    @model_validator(mode="after")
    def _fits_in_range(self):
        if self.mean_lum * (1 + self.contrast) > 255 + 1e-9:
            best = 255 / self.mean_lum - 1 if self.mean_lum > 0 else 1.0
            raise ValueError(f"contrast {self.contrast:g} around mean_lum {self.mean_lum:g} "
                             f"would exceed 255 (the largest contrast there is {best:.3g})")
        return self


def render_grating(params: GratingParams, *, size, fps, seed):
    height, width = size
    if params.spatial_frequency >= width / 2:
        raise StimulusProblem(f"spatial_frequency {params.spatial_frequency:g} cycles per "
                              f"image width must be below {width / 2:g} (half the width in px) "
                              "or the grating aliases")
    if params.temporal_frequency >= fps / 2:
        raise StimulusProblem(f"temporal_frequency {params.temporal_frequency:g} Hz must be "
                              f"below fps / 2 = {fps / 2:g} Hz or the drift direction aliases")
    n = duration_frames(params.duration, params.frames, fps)
    out = allocate(n, height, width)
    theta = np.deg2rad(params.orientation)
    x = np.arange(width) - (width - 1) / 2
    y = np.arange(height) - (height - 1) / 2
    along = x[None, :] * np.cos(theta) - y[:, None] * np.sin(theta)  # rows grow downwards
    cycles_per_px = params.spatial_frequency / width
    spatial = 2 * np.pi * cycles_per_px * along + np.deg2rad(params.phase)
    amplitude = params.mean_lum * params.contrast
    for t in range(n):
        drift = 2 * np.pi * params.temporal_frequency * t / fps
        out[t] = params.mean_lum + amplitude * np.sin(spatial - drift)
    return out
