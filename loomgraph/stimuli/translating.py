"""Translating and diverging disks (thesis 3.2.2 Fig. 3.7(b), 3.2.5 Fig. 3.12, Table 3.2).

The thesis' translating stimuli are a 20 x 20 px black disk crossing the view from left to
right at loom-like (accelerating) speed, and four 5 x 5 px black disks leaving the centre
towards left, right, up and down at 10, 20 or 30 px/s.  Both must *not* trigger a collision
alarm.  Either can also move at constant speed.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from ._params import DiskSceneParams, Motion, StimulusProblem, duration_frames
from ._render import Disk, DiskPainter, motion_progress, with_static_frames

def _loom_ratio():
    return Field(
        40.0, gt=1, le=10_000,
        description="for motion='loomlike': size ratio (last / first) of the looming disk "
                    "whose time course the position follows; larger = stronger acceleration")


class TranslatingParams(DiskSceneParams):
    """A disk crossing the frame horizontally, by default left to right (thesis 3.2.5).

    The disk starts just outside the left edge and ends just outside the right edge
    (start_x and end_x move these points; start_x > end_x crosses right to left).  The
    number of motion frames is distance / speed * fps + 1, so ``speed`` is the constant
    speed, or the mean speed of the loom-like motion whose position follows the looming
    curve (slow at first, fastest at the end).
    """

    diameter: float = Field(20.0, gt=0, le=100_000, description="disk diameter, in px")
    motion: Motion = Field(
        "exponential",
        description="[choice] 'exponential' (default): position follows the looming disk's "
                    "exponential time course; 'loomlike': the hyperbolic 1/(t_c - t) course; "
                    "'constant': constant speed")
    speed: float = Field(
        100.0, gt=0, le=1_000_000,
        description="speed ('constant') or mean speed ('loomlike'), in px/s")
    loom_ratio: float = _loom_ratio()
    start_x: float | None = Field(
        None, ge=-100_000, le=100_000,
        description="disk centre at the first motion frame, in px from the left pixel's "
                    "centre; none = just outside the left edge (-0.5 - diameter/2)")
    end_x: float | None = Field(
        None, ge=-100_000, le=100_000,
        description="disk centre at the last motion frame, in px; none = just outside the "
                    "right edge (W - 0.5 + diameter/2)")
    center_y: float | None = Field(
        None, ge=-100_000, le=100_000,
        description="vertical position of the disk centre, in px from the top pixel's "
                    "centre; none = vertically centred")


def render_translating(params: TranslatingParams, *, size, fps, seed):
    height, width = size
    radius = params.diameter / 2
    start = -0.5 - radius if params.start_x is None else params.start_x
    end = width - 0.5 + radius if params.end_x is None else params.end_x
    distance = abs(end - start)
    if distance == 0:
        raise StimulusProblem("start_x and end_x are equal: the disk would not move")
    step = params.speed / fps
    n = math.floor(distance / step + 1e-9) + 1
    if n > 1_000_000:
        raise StimulusProblem(f"crossing {distance:g} px at {params.speed:g} px/s would take "
                              f"{n} frames; raise the speed")
    n = max(n, 2)
    direction = 1.0 if end > start else -1.0
    if params.motion == "constant":
        xs = start + direction * step * np.arange(n)
    else:
        xs = start + (end - start) * motion_progress(n, params.motion, params.loom_ratio)
    xs = with_static_frames(xs, params.leading_frames, params.hold_frames)
    y = (height - 1) / 2 if params.center_y is None else params.center_y
    painter = DiskPainter(height, width, params)
    return painter.render([[Disk(float(x), y, params.diameter)] for x in xs])


class DivergingParams(DiskSceneParams):
    """Disks leaving the centre in evenly spaced directions (thesis 3.2.5, Fig. 3.12).

    ``count`` disks start ``start_radius`` px from the centre and move outwards along
    directions angle, angle + 360/count, ... (degrees counter-clockwise from rightwards, so
    the default four go right, up, left and down).  With motion='loomlike' their distance
    from the centre follows the looming time course and covers the same total distance as
    the constant-speed motion.
    """

    count: int = Field(4, ge=1, le=360, description="number of disks")
    diameter: float = Field(5.0, gt=0, le=100_000, description="disk diameter, in px")
    speed: float = Field(
        20.0, gt=0, le=1_000_000,
        description="outward speed ('constant') or mean outward speed ('loomlike'), in px/s "
                    "(the thesis uses 10, 20 and 30)")
    motion: Motion = Field(
        "constant",
        description="'constant': constant outward speed; 'loomlike': accelerating like the "
                    "looming time course")
    loom_ratio: float = _loom_ratio()
    duration: float = Field(
        2.0, gt=0, le=3600,
        description="duration of the motion, in s (used when frames is none)")
    frames: int | None = Field(
        None, ge=2, le=1_000_000,
        description="number of motion frames; none = round(fps * duration)")
    start_radius: float = Field(
        0.0, ge=0, le=100_000, description="distance of the disks from the centre at the "
                                            "first motion frame, in px")
    angle: float = Field(
        0.0, ge=-360, le=360,
        description="direction of the first disk, in degrees counter-clockwise from "
                    "rightwards")
    center_x: float | None = Field(
        None, ge=-100_000, le=100_000,
        description="horizontal position of the point the disks leave, in px; none = frame "
                    "centre")
    center_y: float | None = Field(
        None, ge=-100_000, le=100_000,
        description="vertical position of the point the disks leave, in px; none = frame "
                    "centre")


def render_diverging(params: DivergingParams, *, size, fps, seed):
    height, width = size
    n = max(2, duration_frames(params.duration, params.frames, fps))
    travel = params.speed * (n - 1) / fps
    if params.motion == "constant":
        radii = params.start_radius + params.speed * np.arange(n) / fps
    else:
        radii = params.start_radius + travel * motion_progress(n, params.motion, params.loom_ratio)
    radii = with_static_frames(radii, params.leading_frames, params.hold_frames)
    cx = (width - 1) / 2 if params.center_x is None else params.center_x
    cy = (height - 1) / 2 if params.center_y is None else params.center_y
    angles = np.deg2rad(params.angle + 360.0 * np.arange(params.count) / params.count)
    ux, uy = np.cos(angles), -np.sin(angles)  # image rows grow downwards
    frames = [[Disk(float(cx + r * a), float(cy + r * b), params.diameter)
               for a, b in zip(ux, uy)] for r in radii]
    return DiskPainter(height, width, params).render(frames)
