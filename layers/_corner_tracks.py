"""The corner tracks shared by the sparse warning layers (``feature_looms``,
``frontal_looms``; not from the thesis): a table of Shi–Tomasi corners followed frame to
frame by Lucas–Kanade, each row with its positions over a window, and the numbers the layers
keep from frame to frame."""

from __future__ import annotations

import math

import cv2
import numpy as np

from loomgraph import LayerParams, Port, param, state_record

# the columns of the point table (one row per tracked corner)
ALIVE, AGE, STREAK, SPEED = range(4)
# the numbers kept from frame to frame
MEMORY = state_record(started=np.float64,   # 1 once a frame of this scene was seen, else 0
                      gap=np.float64,       # frame intervals since the last new frame
                      # the outputs of the last new frame, held over a repeated one
                      risk=np.float64, ttc=np.float64, miss=np.float64,
                      bearing_x=np.float64, bearing_y=np.float64)


def track(last, current, hist, info):
    """Follows the live points from ``last`` to ``current`` by pyramidal Lucas–Kanade
    (OpenCV), forward–backward checked (a point must come back within 0.5 px); lost points
    die.  Shifts each point's position history by one frame."""
    live = np.flatnonzero(info[:, ALIVE] > 0)
    hist[:, :-1] = hist[:, 1:]
    if live.size == 0:
        return live
    p0 = hist[live, -2].astype(np.float32).reshape(-1, 1, 2)
    p1, ok, _ = cv2.calcOpticalFlowPyrLK(last, current, p0, None, winSize=(15, 15), maxLevel=3)
    back, ok2, _ = cv2.calcOpticalFlowPyrLK(current, last, p1, None, winSize=(15, 15),
                                           maxLevel=3)
    h, w = current.shape
    q = p1[:, 0]
    good = (ok[:, 0] == 1) & (ok2[:, 0] == 1) & \
        (np.linalg.norm((back - p0)[:, 0], axis=1) < 0.5) & \
        (q[:, 0] >= 0) & (q[:, 0] < w) & (q[:, 1] >= 0) & (q[:, 1] < h)
    hist[live, -1] = q
    info[live[~good]] = 0.0
    info[live[good], AGE] += 1.0
    return live[good]


def replenish(current, hist, info, spacing):
    """New Shi–Tomasi corners (OpenCV) in the free rows of the point table, at least
    ``spacing`` px from the live points."""
    free = np.flatnonzero(info[:, ALIVE] == 0)
    if free.size < max(8, len(info) // 8):
        return
    mask = np.full(current.shape, 255, np.uint8)
    for x, y in hist[info[:, ALIVE] > 0, -1]:
        cv2.circle(mask, (int(x), int(y)), int(spacing), 0, -1)
    found = cv2.goodFeaturesToTrack(current, int(free.size), 0.01, spacing, mask=mask,
                                    blockSize=5)
    if found is None:
        return
    found = found[:, 0][: free.size]
    rows = free[: len(found)]
    hist[rows] = found[:, None, :]
    info[rows] = 0.0
    info[rows, ALIVE] = 1.0


def hold(memory, risk, ttc, miss, bearing_x, bearing_y):
    """Keeps this frame's outputs, for a repeated frame to give again."""
    memory.risk, memory.ttc, memory.miss = risk[0], ttc[0], miss[0]
    memory.bearing_x, memory.bearing_y = bearing_x[0], bearing_y[0]


def next_streak(streak, risky, gap, decay):
    """The points' streaks after a frame ``gap`` intervals on: up by ``gap`` where the point
    is in a risky group; elsewhere back to 0, or (``decay``) down by ``gap`` to no less than
    0, so that one frame's regrouping does not undo a steady object's streak."""
    rest = np.maximum(streak - gap, 0.0) if decay else np.zeros_like(streak)
    return np.where(risky, streak + gap, rest)


def begin_frame(luminance, cut, outputs, hist, info, last, stamps, memory, spacing):
    """A layer's frame, up to its own readout: the ``outputs`` (risk, ttc, miss,
    bearing_x, bearing_y) set to "no risk", then
    - on a ``cut`` (or the first frame) every point restarts and new corners are found;
    - on a repeated frame (nothing moved) the last new frame's outputs are held;
    in both cases None is returned, the frame done.  Otherwise the live points are followed
    to this frame and ``(current, gap, live)`` returned: the frame as 8-bit grey, the frame
    intervals since the last new frame (more than one after a repeated frame, so that
    speeds stay per second and spans in seconds whatever the repeats), and the rows of the
    points that were followed."""
    risk, ttc, miss, bearing_x, bearing_y = outputs
    current = np.clip(luminance, 0, 255).astype(np.uint8)
    risk[0], ttc[0], miss[0], bearing_x[0], bearing_y[0] = 0.0, math.inf, math.inf, -1.0, -1.0
    if cut[0] or memory.started == 0.0:
        info[...] = 0.0                  # a new scene: every point starts afresh
        last[...] = current
        memory.started = 1.0
        memory.gap = 0.0
        stamps[...] = 0.0
        end_frame(current, outputs, hist, info, memory, spacing)
        return None
    memory.gap += 1.0
    if not np.any(current != last):      # a repeated frame: nothing moved, hold
        risk[0], ttc[0], miss[0] = memory.risk, memory.ttc, memory.miss
        bearing_x[0], bearing_y[0] = memory.bearing_x, memory.bearing_y
        return None
    gap = memory.gap
    memory.gap = 0.0
    stamps[:-1] = stamps[1:]
    stamps[-1] = stamps[-2] + gap
    live = track(last, current, hist, info)
    last[...] = current
    return current, gap, live


def end_frame(current, outputs, hist, info, memory, spacing):
    """A layer's frame, after its readout: the outputs kept for a repeated frame to give
    again, and new corners found in the free rows of the point table."""
    hold(memory, *outputs)
    replenish(current, hist, info, spacing)


#: the layer state of the corner tracks: positions, the point table, the last frame, the
#: frame stamps of the window and the numbers kept from frame to frame
STATE = ("hist", "info", "last", "stamps", "memory")


def ports(thing, miss_unit):
    """The input and output ports of a sparse warning layer whose outputs describe its most
    threatening ``thing`` (an object, a patch)."""
    inputs = {"luminance": Port("frame", "luminance, grey levels 0..255"),
              "cut": Port("flag", "true on a scene cut (every point restarts)", optional=True)}
    outputs = {"risk": Port("scalar", f"collision risk of the most threatening {thing}, 0..1"),
               "ttc": Port("scalar", "its time to contact τ, s (+inf: none)"),
               "miss": Port("scalar", f"its lateral offset at contact, {miss_unit}"),
               "bearing_x": Port("scalar", "its centre, fraction of the frame width (−1: none)"),
               "bearing_y": Port("scalar", "its centre, fraction of the frame height (−1: none)")}
    return inputs, outputs


class CornerTrackParams(LayerParams):
    """The corner tracks' parameters, shared by the sparse warning layers."""

    max_points: int = param(400, ge=8, le=10000, doc="corners tracked at once")
    window: float = param(0.25, gt=0, le=5, unit="s", choice=True,
                          doc="span over which an object's growth is measured [choice]")
    spacing: float = param(0.015, gt=0, le=0.5, unit="frame widths",
                           doc="least distance between corners")
    inlier_px: float = param(1.0, gt=0, le=50, unit="px",
                             doc="RANSAC inlier distance of the camera's motion (an object's "
                                 "fit: twice it)")


def window_frames(params, context):
    """The window in frames at the context's frame rate (at least one)."""
    return max(1, int(round(params.window * context.fps)))


def empty_tracks(params, context):
    """Empty corner tracks: ``max_points`` rows, each with its positions over the window."""
    frames = window_frames(params, context)
    n = int(params.max_points)
    return {"hist": np.zeros((n, frames + 1, 2)), "info": np.zeros((n, 4)),
            "last": np.zeros((context.height, context.width), np.uint8),
            "stamps": np.zeros(frames + 1), "memory": np.zeros(*MEMORY)}
