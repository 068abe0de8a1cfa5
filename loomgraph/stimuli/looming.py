"""Looming and receding disks (thesis 3.2.2 Fig. 3.7(a), 3.2.5 Fig. 3.12 and Table 3.2).

The thesis' looming stimulus is a black disk on a uniform background growing from 1 x 1 to
40 x 40 px "with exponentially increasing speed", i.e. as the image of an object approaching
at constant speed: its diameter grows as 1/(t_c - t).  Backgrounds of 255, 191, 128 and 64
(I_b = 1, 0.75, 0.5, 0.25) give the contrasts of Fig. 3.12.  The receding disk is the
time-reverse of the looming one (receding objects are a weakness noted in thesis 7.2).
Textured disks and photographic backgrounds (Figs 3.16-3.19) are available through
``object_texture`` and ``background_texture``.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field, model_validator

from ._params import DiskSceneParams, Motion
from ._render import Disk, DiskPainter, motion_progress, with_static_frames


class _ApproachParams(DiskSceneParams):
    motion: Motion = Field(
        "exponential",
        description="[choice] 'exponential' (default): diameter grows by the same factor "
                    "every frame, the thesis' 'speed changed in an exponential manner' "
                    "(3.2.5); 'loomlike': diameter grows as 1/(t_c - t), an object "
                    "approaching at constant speed; 'constant': diameter changes linearly")
    approach_time: float = Field(
        1.0, gt=0, le=3600,
        description="duration of the size change, in s (used when approach_frames is none)")
    approach_frames: int | None = Field(
        None, ge=2, le=1_000_000,
        description="number of frames of the size change, first and last size included; "
                    "none = round(fps * approach_time)")
    center_x: float | None = Field(
        None, ge=-100_000, le=100_000,
        description="horizontal position of the disk centre, in px from the left pixel's "
                    "centre; none = frame centre")
    center_y: float | None = Field(
        None, ge=-100_000, le=100_000,
        description="vertical position of the disk centre, in px from the top pixel's "
                    "centre; none = frame centre")

    def approach_length(self, fps: float) -> int:
        if self.approach_frames is not None:
            return self.approach_frames
        return max(2, round(fps * self.approach_time))


class LoomingParams(_ApproachParams):
    """A disk growing at the centre like an approaching object (thesis 3.2.5, Fig. 3.12).

    Frames: leading_frames showing the disk at start_size, approach_frames in which the
    diameter grows to end_size (reached at the last approach frame), then hold_frames at
    end_size.
    """

    start_size: float = Field(
        1.0, gt=0, le=100_000, description="diameter at the first approach frame, in px")
    end_size: float = Field(
        40.0, gt=0, le=100_000, description="diameter at the last approach frame, in px")

    @model_validator(mode="after")
    def _grows(self):
        if not self.end_size > self.start_size:
            raise ValueError(f"end_size ({self.end_size:g}) must be larger than start_size "
                             f"({self.start_size:g}) for a looming disk; use 'receding' for "
                             "a shrinking one")
        return self


class RecedingParams(_ApproachParams):
    """A disk shrinking at the centre like a receding object: looming played backwards.

    Frames: leading_frames showing the disk at start_size, approach_frames in which the
    diameter shrinks to end_size following the time-reversed looming curve, then
    hold_frames at end_size.  With the sizes and static frames swapped it is exactly the
    time-reverse of 'looming' (thesis 7.2 names receding objects as a known weakness).
    """

    start_size: float = Field(
        40.0, gt=0, le=100_000, description="diameter at the first receding frame, in px")
    end_size: float = Field(
        1.0, gt=0, le=100_000, description="diameter at the last receding frame, in px")

    @model_validator(mode="after")
    def _shrinks(self):
        if not self.start_size > self.end_size:
            raise ValueError(f"start_size ({self.start_size:g}) must be larger than end_size "
                             f"({self.end_size:g}) for a receding disk; use 'looming' for a "
                             "growing one")
        return self


def growing_diameters(small: float, large: float, n: int, motion: str) -> np.ndarray:
    """Diameters over ``n`` frames growing from ``small`` to ``large`` px."""
    return small + (large - small) * motion_progress(n, motion, large / small)


def _disk_frames(params: _ApproachParams, diameters: np.ndarray, size: tuple[int, int]):
    height, width = size
    x = (width - 1) / 2 if params.center_x is None else params.center_x
    y = (height - 1) / 2 if params.center_y is None else params.center_y
    return DiskPainter(height, width, params).render([[Disk(x, y, float(d))] for d in diameters])


def render_looming(params: LoomingParams, *, size, fps, seed):
    n = params.approach_length(fps)
    diameters = growing_diameters(params.start_size, params.end_size, n, params.motion)
    diameters = with_static_frames(diameters, params.leading_frames, params.hold_frames)
    return _disk_frames(params, diameters, size)


def render_receding(params: RecedingParams, *, size, fps, seed):
    n = params.approach_length(fps)
    # the exact reverse of the looming series, so that receding == looming[::-1]
    diameters = growing_diameters(params.end_size, params.start_size, n, params.motion)[::-1]
    diameters = with_static_frames(diameters, params.leading_frames, params.hold_frames)
    return _disk_frames(params, diameters, size)
