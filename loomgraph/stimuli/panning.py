"""A photograph panning across the view (thesis 3.2.4 (2), Fig. 3.11).

The thesis shifts panoramic natural scenes at 100 px/s, sampled at 100 fps, to imitate the
fast "saccadic" eye movements of animals; the LGMD1 model must suppress them.  Here the
scene is one of the photographs shipped with scikit-image, converted to grey, scaled to the
frame height and extended sideways with mirrored copies (so there is no seam) until it is
wide enough for the whole pan.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field, field_validator

from ._params import StimulusParams, StimulusProblem, duration_frames
from ._render import allocate
from ._textures import TEXTURES, check_texture_name, load_texture, resize


class PanningParams(StimulusParams):
    """A grey photograph sliding horizontally at constant speed (thesis 3.2.4, Fig. 3.11).

    Frame t shows the scene shifted by speed * t / fps px; fractional shifts are linearly
    interpolated between neighbouring columns, so the motion is smooth at any speed.
    """

    texture: str = Field(
        "grass", description="the photograph: one of " + ", ".join(TEXTURES))
    speed: float = Field(
        100.0, ge=-100_000, le=100_000,
        description="speed of the scene, in px/s; positive moves the content to the right "
                    "(the view pans left), negative to the left")
    scale: float = Field(
        1.0, ge=1, le=16,
        description="height of the scaled photograph in frame heights (1 = fits the frame "
                    "height; larger zooms in and shows the middle band)")
    duration: float = Field(
        1.0, gt=0, le=3600, description="length of the stimulus, in s (used when frames is "
                                        "none)")
    frames: int | None = Field(
        None, ge=1, le=1_000_000, description="number of frames; none = round(fps * duration)")

    @field_validator("texture")
    @classmethod
    def _known_texture(cls, value: str) -> str:
        return check_texture_name(value)


def _panorama(image: np.ndarray, height: int, scale: float, min_width: int) -> np.ndarray:
    """The photograph scaled to ``scale * height`` rows, cropped to the middle ``height``
    rows and repeated with alternate mirror images to at least ``min_width`` columns."""
    ih, iw = image.shape
    new_h = max(height, round(scale * height))
    new_w = max(1, round(iw * new_h / ih))
    scaled = resize(image, new_w, new_h)
    top = (new_h - height) // 2
    band = scaled[top:top + height]
    copies = math.ceil(min_width / new_w)
    if copies > 10_000:
        raise StimulusProblem("the pan is too long for the photograph; shorten it")
    tiles = [band if i % 2 == 0 else band[:, ::-1] for i in range(copies)]
    return np.ascontiguousarray(np.concatenate(tiles, axis=1), dtype=np.float32)


def render_panning(params: PanningParams, *, size, fps, seed):
    height, width = size
    n = duration_frames(params.duration, params.frames, fps)
    out = allocate(n, height, width)
    step = params.speed / fps  # px per frame
    total = abs(step) * (n - 1)
    scene = _panorama(load_texture(params.texture), height, params.scale,
                      width + math.floor(total) + 2)
    # frame t shows scene columns starting at x0(t); content moves by +step per frame
    start = total if step > 0 else 0.0
    for t in range(n):
        x0 = max(0.0, start - step * t)
        i = math.floor(x0)
        f = np.float32(x0 - i)
        left = scene[:, i:i + width]
        if f == 0:
            out[t] = left
        else:
            out[t] = (1 - f) * left + f * scene[:, i + 1:i + 1 + width]
    return out
