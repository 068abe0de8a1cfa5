"""Feature looms: sparse corner tracks, the camera's motion fitted over them, the tracks
that move against it grouped into objects, each with its time to contact from the scale
change fitted to its points (not from the thesis)."""

from __future__ import annotations

import math
from typing import Literal

import cv2
import numpy as np

from loomgraph import Layer, param
from ._collision_course import approach_risk
from ._corner_tracks import (AGE, SPEED, STREAK, STATE, CornerTrackParams, begin_frame,
                             empty_tracks, end_frame, next_streak, ports,
                             window_frames)


def _groups(xy, cell, shape):
    """Connected groups of points on a grid of ``cell`` px (8-connected cells, OpenCV's
    connected components): a label per point."""
    h, w = shape
    gw, gh = int(math.ceil(w / cell)), int(math.ceil(h / cell))
    grid = np.zeros((gh, gw), np.uint8)
    gx = np.clip((xy[:, 0] / cell).astype(int), 0, gw - 1)
    gy = np.clip((xy[:, 1] / cell).astype(int), 0, gh - 1)
    grid[gy, gx] = 1
    _, labels = cv2.connectedComponents(grid, connectivity=8)
    return labels[gy, gx]


def _motion_groups(xy, moved, radius, max_diff):
    """Connected groups of points, two points linked when they lie within ``radius`` px of
    each other and their motions ``moved`` differ by less than ``max_diff``: a label per
    point.  (Connected components of this small point graph by label
    propagation: OpenCV's components work on images, and the core install has no graph
    library.)"""
    near = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1)) < radius
    alike = np.hypot(*(moved[:, None, :] - moved[None, :, :]).transpose(2, 0, 1)) < max_diff
    link = near & alike
    labels = np.arange(len(xy))
    while True:
        spread = np.where(link, labels[None, :], len(xy)).min(axis=1)
        if np.array_equal(spread, labels):
            return labels
        labels = spread


def _log_scale(now, then, inlier_px):
    """The object's scale change from ``then`` to ``now``: a similarity ``now = σ R then + t``
    fitted to its points by RANSAC (OpenCV's estimateAffinePartial2D, inliers within
    ``inlier_px`` px), so points of the background grouped with it do not dilute it.
    Returns (ln σ, the inliers) or None."""
    fit, inl = cv2.estimateAffinePartial2D(then, now, method=cv2.RANSAC,
                                           ransacReprojThreshold=inlier_px)
    if fit is None:
        return None
    return math.log(max(math.hypot(fit[0, 0], fit[1, 0]), 1e-6)), inl[:, 0] == 1


def feature_looms_kernel(luminance, cut, risk, ttc, miss, bearing_x, bearing_y,
                         hist, info, last, stamps, memory,
                         fps, window, spacing, inlier_px, min_speed, cell, min_points,
                         horizon, max_miss, min_age, top, link, decay):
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
            predicted = p0 @ fit[:, :2].T + fit[:, 2]
            residual = p1 - predicted
            # the camera's expansion about the centre, put back: the object's image velocity
            # compensated for the camera's rotation only (px/frame)
            scale = math.hypot(fit[0, 0], fit[1, 0]) - 1.0
            centre = np.array([0.5 * (w - 1), 0.5 * (h - 1)])
            velocity = residual + scale * (p0 - centre)
            k = 1.0 - math.exp(-gap / (0.1 * fps))   # 0.1 s smoothing of each point's speed
            speed = np.hypot(*residual.T) * fps / gap
            info[live, SPEED] += k * (speed - info[live, SPEED])
            ripe = info[live, AGE] >= window
            moving = ripe & (info[live, SPEED] > min_speed)
            best = (0.0, math.inf, math.inf, -1.0, -1.0)
            streak = np.zeros(live.size)
            if moving.sum() >= min_points:
                idx = np.flatnonzero(moving)
                span = stamps[-1] - stamps[-1 - window]   # the window, in frame intervals
                if link > 0.0:
                    rows = live[idx]
                    # each point's displacement over the window: two neighbours are one
                    # object only when they moved alike (a car beside a roadside wall)
                    labels = _motion_groups(p1[idx], hist[rows, -1] - hist[rows, -1 - window],
                                            2.0 * cell, link * span)
                else:
                    labels = _groups(p1[idx], cell, (h, w))
                for g in np.unique(labels):
                    mine = idx[labels == g]
                    if mine.size < min_points:
                        continue
                    rows = live[mine]
                    found = _log_scale(hist[rows, -1], hist[rows, -1 - window],
                                       2.0 * inlier_px)
                    if found is None or found[0] <= 0.0 or found[1].sum() < min_points:
                        continue
                    ls, keep = found
                    mine, rows = mine[keep], rows[keep]
                    tau = span / (fps * ls)
                    lo, hi = p1[mine].min(axis=0), p1[mine].max(axis=0)
                    width = max(hi[0] - lo[0], 0.05 * w)
                    c = p1[mine].mean(axis=0)
                    vx = float(np.median(velocity[mine, 0])) * fps / gap
                    m = abs(vx) * tau / width
                    below = 1.0 if c[1] >= top * h else 0.0
                    r = approach_risk(tau, m, horizon, max_miss) * below
                    if r > 0.0:
                        streak[mine] = 1.0
                    steady = min(1.0, float(np.median(info[rows, STREAK])) / min_age) \
                        if min_age > 0 else 1.0
                    if r * steady > best[0]:
                        best = (r * steady, tau, m, (c[0] + 0.5) / w, (c[1] + 0.5) / h)
            info[live, STREAK] = next_streak(info[live, STREAK], streak > 0, gap, decay)
            risk[0], ttc[0], miss[0], bearing_x[0], bearing_y[0] = best
    end_frame(current, outputs, hist, info, memory, spacing)


class FeatureLooms(Layer):
    """Feature looms (not from the thesis): objects that move against the camera's motion,
    found from sparse corner tracks, each with its time to contact from the scale change
    fitted to its points; the output is the most threatening one.

    Points: Shi–Tomasi corners (at least ``spacing`` of the frame width apart, up to
    ``max_points``) followed frame to frame by pyramidal Lucas–Kanade, forward–backward
    checked; each keeps its positions over the last ``window`` s.  Camera: a similarity
    ``p' = A p + t`` fitted over all points by RANSAC (OpenCV's estimateAffinePartial2D,
    inliers within ``inlier_px`` px); a point's residual is ``r = p' − (A p + t)``, its
    speed ``|r| · fps`` smoothed over 0.1 s.  Objects: the points older than the window and
    faster than ``min_speed`` frame widths/s, grouped by 8-connected cells of ``cell``
    frame widths (OpenCV's connected components); with ``link`` > 0, two of them are linked
    instead when they lie within ``2 · cell`` of each other and their displacements over the
    window differ by less than ``link · window`` frame widths, and the groups are the linked
    sets (so a car does not merge with the roadside beside it); a group needs
    ``min_points`` points.
    Time to contact: with ``s`` the scale of a similarity fitted by RANSAC to its points'
    positions now against ``window`` s ago (the inliers, at least ``min_points``, are the
    object), ``τ = window / ln s`` s (the image of an approaching object
    grows as 1/Z, ``ṡ/s = −Ż/Z = 1/τ``).  Course: its image velocity compensated for the
    camera's rotation, ``ẋ = fps · median(r_x + (σ − 1)(x − c_x))`` (σ the fitted scale),
    gives the lateral offset at contact in its own widths ``m = |ẋ| τ / width`` (from
    ``X_c = X + Ẋ τ`` and ``width = f W / Z``).  Risk ``= (1 − τ / horizon)+ · (1 − (m /
    max_miss)²)+ · [ȳ ≥ top · height] · min(1, streak / min_age)``, the streak being the
    median count of frames its points have been in a risky group (with ``streak: decay``, a
    point outside one loses a frame of it per frame instead of restarting).  Outputs: the largest
    risk, its ``ttc``, ``miss`` and centre ``bearing_x, bearing_y`` (fractions of the frame;
    −1 with no risk).  A repeated frame holds, and the motion after it spans the frame
    intervals since the last new frame: speeds are per second, the window's span (``τ``'s
    numerator) in seconds and the streak in frame intervals, so a repeated frame standing in
    for a lost one leaves the time to contact as it was.  A ``cut`` restarts every point.  A
    library-calling kernel (OpenCV's corners, Lucas–Kanade, RANSAC fit, components; the
    point table and the grouping's bookkeeping are a few lines no library holds).
    """

    name = "feature_looms"
    inputs, outputs = ports("object", "object widths")
    state = STATE

    class Params(CornerTrackParams):
        min_speed: float = param(0.05, ge=0, le=10, unit="frame widths/s", choice=True,
                                 doc="residual speed from which a point moves on its own [choice]")
        cell: float = param(0.06, gt=0, le=1, unit="frame widths", choice=True,
                            doc="grid cell that groups moving points into objects [choice]")
        min_points: int = param(6, ge=3, le=1000, choice=True,
                                doc="points an object needs [choice]")
        horizon: float = param(2.0, gt=0, le=60, unit="s", choice=True,
                               doc="time to contact from which an object is a risk [choice]")
        max_miss: float = param(1.0, ge=0, le=1000, unit="object widths",
                                doc="offset at contact beyond which an object passes (0: none)")
        min_age: float = param(0.1, ge=0, le=60, unit="s",
                               doc="time in a risky group at which the risk is full")
        top: float = param(0.3, ge=0, le=1, unit="frame heights",
                           doc="an object's centre above this line (the sky) is no risk")
        link: float = param(0.0, ge=0, le=10, unit="frame widths/s", choice=True,
                            doc="moving points within two cells of each other are one group "
                                "only when their displacements over the window differ by less "
                                "than this times the window (0: by the cells alone; the cost "
                                "grows as the square of the moving points) [choice]")

        streak: Literal["restart", "decay"] = param(
            "restart", choice=True,
            doc="a point's streak outside a risky group: it restarts from 0 (restart), or it "
                "runs down by the frame intervals it spends outside one (decay), so that "
                "one frame's regrouping does not undo the steadiness [choice]")

    @classmethod
    def initial_state(cls, params, context):
        return empty_tracks(params, context)

    @staticmethod
    def constants(params, context):
        w = context.width
        return (float(context.fps), window_frames(params, context),
                max(2.0, float(params.spacing) * w), float(params.inlier_px),
                float(params.min_speed) * w, float(params.cell) * w, int(params.min_points),
                float(params.horizon), float(params.max_miss),
                float(params.min_age) * context.fps, float(params.top),
                float(params.link) * w / context.fps, params.streak == "decay")

    kernel = feature_looms_kernel
