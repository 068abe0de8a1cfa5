"""Frontal looms: patches of the image whose corner tracks expand uniformly, the way a
surface facing the camera does, each with its time to contact from that expansion (not
from the thesis)."""

from __future__ import annotations

import math
from typing import Literal

import cv2
import numpy as np

from loomgraph import Layer, param
from ._collision_course import approach_risk
from ._corner_tracks import (AGE, STREAK, STATE, CornerTrackParams, begin_frame,
                             empty_tracks, end_frame, next_streak, ports,
                             window_frames)


def _patch_motion(then, now, inlier_px):
    """The affine motion ``now = A then + t`` of a patch's points, fitted by RANSAC
    (OpenCV's estimateAffine2D, inliers within ``inlier_px`` px).  Returns (its expansion
    ``ln √det A``, its deformation relative to that expansion, the inliers) or None.  The
    deformation is the size of ``A``'s symmetric trace-free part,
    ``√(((a₁₁ − a₂₂)/2)² + ((a₁₂ + a₂₁)/2)²)``: 0 for a surface facing the camera, which
    only scales; about half the expansion for the road, whose image stretches twice as
    fast down the frame as across it."""
    fit, inl = cv2.estimateAffine2D(then, now, method=cv2.RANSAC,
                                    ransacReprojThreshold=inlier_px)
    if fit is None:
        return None
    a = fit[:, :2]
    det = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
    if det <= 1.0:
        return None
    grow = 0.5 * math.log(det)
    shear = math.hypot(0.5 * (a[0, 0] - a[1, 1]), 0.5 * (a[0, 1] + a[1, 0]))
    return grow, shear / grow, inl[:, 0] == 1


def _patches(h, w, sizes, top):
    """The squares ``(x0, y0, side)`` of each side in ``sizes`` (px, 0: none) at half-side
    steps over the frame below the sky line ``top · h``."""
    found = []
    for size in sizes:
        if size <= 0.0:
            continue
        step = max(1.0, 0.5 * size)
        ys = np.arange(top * h, max(top * h, h - size) + 1e-9, step)
        xs = np.arange(0.0, max(0.0, w - size) + 1e-9, step)
        found += [(x, y, size) for y in ys for x in xs]
    return found


def frontal_looms_kernel(luminance, cut, risk, ttc, miss, bearing_x, bearing_y,
                         hist, info, last, stamps, memory,
                         fps, window, spacing, inlier_px, patch, large_patch, min_points,
                         max_shear, horizon, max_miss, min_age, top, decay):
    h, w = luminance.shape
    outputs = (risk, ttc, miss, bearing_x, bearing_y)
    begun = begin_frame(luminance, cut, outputs, hist, info, last, stamps, memory, spacing)
    if begun is None:
        return
    current, gap, live = begun
    if live.size >= 8:
        p0, p1 = hist[live, -2], hist[live, -1]
        fit, _ = cv2.estimateAffinePartial2D(p0, p1, method=cv2.RANSAC,
                                             ransacReprojThreshold=inlier_px)
        if fit is not None:
            # each point's image velocity with the camera's rotation taken out (px/s): the
            # residual of the camera's similarity with its expansion about the centre put back
            scale = math.hypot(fit[0, 0], fit[1, 0]) - 1.0
            centre = np.array([0.5 * (w - 1), 0.5 * (h - 1)])
            velocity = (p1 - (p0 @ fit[:, :2].T + fit[:, 2]) + scale * (p0 - centre)) * fps / gap
            ripe = np.flatnonzero(info[live, AGE] >= window)
            now, then = hist[live[ripe], -1], hist[live[ripe], -1 - window]
            span = stamps[-1] - stamps[-1 - window]   # the window, in frame intervals
            best = (0.0, math.inf, math.inf, -1.0, -1.0)
            streak = np.zeros(live.size, bool)
            squares = _patches(h, w, (patch, large_patch), top) if ripe.size >= min_points else ()
            for x0, y0, side in squares:
                inside = (now[:, 0] >= x0) & (now[:, 0] < x0 + side) & \
                    (now[:, 1] >= y0) & (now[:, 1] < y0 + side)
                if inside.sum() < min_points:
                    continue
                found = _patch_motion(then[inside], now[inside], 2.0 * inlier_px)
                if found is None or found[1] > max_shear or found[2].sum() < min_points:
                    continue
                grow, _, keep = found
                mine = ripe[np.flatnonzero(inside)[keep]]
                tau = span / (fps * grow)
                lo, hi = p1[mine].min(axis=0), p1[mine].max(axis=0)
                width = max(hi[0] - lo[0], 0.05 * w)
                c = p1[mine].mean(axis=0)
                m = abs(float(np.median(velocity[mine, 0]))) * tau / width
                r = approach_risk(tau, m, horizon, max_miss)
                if r > 0.0:
                    streak[mine] = True
                steady = min(1.0, float(np.median(info[live[mine], STREAK])) / min_age) \
                    if min_age > 0 else 1.0
                if r * steady > best[0]:
                    best = (r * steady, tau, m, (c[0] + 0.5) / w, (c[1] + 0.5) / h)
            info[live, STREAK] = next_streak(info[live, STREAK], streak, gap, decay)
            risk[0], ttc[0], miss[0], bearing_x[0], bearing_y[0] = best
    end_frame(current, outputs, hist, info, memory, spacing)


class FrontalLooms(Layer):
    """Frontal looms (not from the thesis): patches of the frame whose corner tracks expand
    uniformly over the last ``window`` s, as a surface facing the camera does, each with its
    time to contact from that expansion; the output is the most threatening one.  It needs
    no test of motion against the camera: a car straight ahead, near the focus of
    expansion, barely moves against the camera's fitted motion, but it expands, and
    uniformly, where the road beside it stretches.

    Points: the corner tracks of ``feature_looms`` (Shi–Tomasi corners, Lucas–Kanade,
    forward–backward checked).  Patches: squares of ``patch`` frame widths, and of
    ``large_patch`` if set, at half-side steps below the sky line ``top · height``.  In
    each, an affine motion ``p = A q + t`` from the positions ``window`` s ago ``q`` to now
    ``p`` is fitted by RANSAC (OpenCV's estimateAffine2D, inliers within ``2 · inlier_px``
    px, at least ``min_points`` of them).  Its expansion ``ln s = ½ ln det A`` gives
    ``τ = window / ln s`` (the image of an approaching surface grows as 1/Z).  Its
    deformation, the trace-free symmetric part of ``A``,
    ``√(((a₁₁ − a₂₂)/2)² + ((a₁₂ + a₂₁)/2)²)``, is 0 for a surface facing the camera and
    about half of ``ln s`` for the road ahead, whose image grows twice as fast down the
    frame as across it (a ground point at image height y moves as ``ẏ ∝ y²``, ``ẋ ∝ x y``);
    a patch deforming by more than ``max_shear`` of its expansion is no object.  Course and
    risk as in ``feature_looms``: ``m = |ẋ| τ / width`` with ``ẋ`` the inliers' median image
    velocity with the camera's fitted rotation removed and ``width`` their extent across
    the frame (at least 5 % of it), risk ``= (1 − τ / horizon)+ ·
    (1 − (m / max_miss)²)+ · min(1, streak / min_age)``, the streak being the median count
    of frames the patch's points have been in a risky patch.  Outputs: the largest risk, its
    ``ttc``, ``miss`` and centre ``bearing_x, bearing_y`` (fractions of the frame; −1 with no
    risk).  Repeated frames hold and a ``cut`` restarts every point, as in ``feature_looms``.
    A library-calling kernel (OpenCV's corners, Lucas–Kanade and RANSAC fits; the patch
    scan is a few lines no library holds).
    """

    name = "frontal_looms"
    inputs, outputs = ports("patch", "in its inliers' widths")
    state = STATE

    class Params(CornerTrackParams):
        patch: float = param(0.12, gt=0, le=1, unit="frame widths", choice=True,
                             doc="side of the square patches scanned for expansion [choice]")
        large_patch: float = param(0.0, ge=0, le=1, unit="frame widths", choice=True,
                                   doc="the side of a second set of patches scanned as well, "
                                       "for objects larger than ``patch`` (0: none) [choice]")
        min_points: int = param(6, ge=3, le=1000, choice=True,
                                doc="inlier points a patch needs [choice]")
        max_shear: float = param(0.3, ge=0, le=10, choice=True,
                                 doc="deformation, as a fraction of the expansion, above which "
                                     "a patch is not a surface facing the camera [choice]")
        horizon: float = param(2.0, gt=0, le=60, unit="s", choice=True,
                               doc="time to contact from which a patch is a risk [choice]")
        max_miss: float = param(1.0, ge=0, le=1000, unit="patch widths",
                                doc="offset at contact beyond which a patch passes (0: none)")
        min_age: float = param(0.1, ge=0, le=60, unit="s",
                               doc="time in a risky patch at which the risk is full")
        top: float = param(0.3, ge=0, le=1, unit="frame heights",
                           doc="patches above this line (the sky) are not scanned")
        streak: Literal["restart", "decay"] = param(
            "decay", choice=True,
            doc="a point's streak outside a risky patch: it restarts from 0 (restart), or it "
                "runs down by the frame intervals it spends outside one (decay) [choice]")

    @classmethod
    def initial_state(cls, params, context):
        return empty_tracks(params, context)

    @staticmethod
    def constants(params, context):
        w = context.width
        return (float(context.fps), window_frames(params, context),
                max(2.0, float(params.spacing) * w), float(params.inlier_px),
                float(params.patch) * w, float(params.large_patch) * w,
                int(params.min_points), float(params.max_shear),
                float(params.horizon), float(params.max_miss),
                float(params.min_age) * context.fps, float(params.top),
                params.streak == "decay")

    kernel = frontal_looms_kernel
