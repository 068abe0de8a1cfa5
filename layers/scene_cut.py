"""Scene cut: a jump in the frame's appearance far above its recent level (not from the
thesis)."""

from __future__ import annotations

import math
from typing import Literal

import cv2
import numpy as np

from loomgraph import Layer, LayerParams, Port, param, state_record

_GRID = (16, 12)        # the frames are compared as 16 × 12 block means
_BINS = 16              # and as histograms of L / mean(L) over [0, 3)


# The numbers the layer keeps from frame to frame.
MEMORY = state_record(
    started=np.float64,          # 1 once the first frame was seen, else 0
    typical_change=np.float64,   # running mean D over frames that were not cuts (−1: none yet)
    since_cut=np.float64)        # frames since the last cut (counted from the first frame)


def _correlation_change(small, last):
    """``1 − r``, ``r`` the Pearson correlation of two grids of block means: 0 for the same
    layout at any gain and offset (dimming, a flash of the whole frame), about 1 for an
    unrelated one.  A grid without contrast (a blank frame) changes nothing."""
    a = small - small.mean()
    b = last - last.mean()
    norm = math.sqrt(float((a * a).sum()) * float((b * b).sum()))
    if norm <= 1e-6 * small.size:
        return 0.0
    return 1.0 - float((a * b).sum()) / norm


def scene_cut_kernel(luminance, cut, last, last_hist, memory, ratio, min_change, rate,
                     min_shot, correlation):
    frame = np.clip(luminance, 0.0, 255.0).astype(np.float32)
    if correlation:
        # the layout only: block means of the frame as it is (r ignores gain and offset)
        small = cv2.resize(frame, _GRID, interpolation=cv2.INTER_AREA)
        hist = last_hist
    else:
        # normalised by the frame's brightness, so dimming the video changes nothing
        frame *= np.float32(1.0 / max(float(frame.mean()), 1.0))
        small = cv2.resize(frame, _GRID, interpolation=cv2.INTER_AREA)
        hist = cv2.calcHist([frame], [0], None, [_BINS], [0.0, 3.0]).ravel()
        hist /= max(float(hist.sum()), 1.0)
    if memory.started == 0.0:
        last[...] = small
        last_hist[...] = hist
        memory.started, memory.typical_change, memory.since_cut = 1.0, -1.0, 0.0
        cut[0] = False
        return
    memory.since_cut += 1.0
    if correlation:
        change = _correlation_change(small, last)
    else:
        change = max(float(np.abs(small - last).mean()),
                     0.5 * float(np.abs(hist - last_hist).sum()))
    typical = memory.typical_change
    if typical < 0.0:
        # the first change measured: there is nothing to compare it with, so it is the
        # shot's typical change (a clip that starts panning has a large one), not a cut
        memory.typical_change = change
        cut[0] = False
    else:
        jump = change > min_change and change > ratio * typical
        # a shot lasts at least min_shot frames: the run of jumps a flash or a crash makes
        # is one cut, not many
        cut[0] = jump and memory.since_cut >= min_shot
        if cut[0]:
            memory.since_cut = 0.0
        if not jump:
            memory.typical_change = typical + rate * (change - typical)
    last[...] = small
    last_hist[...] = hist


class SceneCut(Layer):
    """Scene cut (not from the thesis): ``cut`` is true on the first frame of a new shot.

    The frame is divided by its mean (so dimming changes nothing) and reduced to 16 × 12
    block means ``B`` and a 16-bin histogram ``H`` of the levels over [0, 3); its change
    from the last frame is ``D(t) = max(mean |B(t) − B(t−1)|, ½ Σ |H(t) − H(t−1)|)``
    (the second catches a cut between two scenes of the same layout); with ``statistic:
    correlation``, ``D(t) = 1 − r(B(t), B(t−1))`` with ``B`` the block means of the frame as it
    is and ``r`` their Pearson correlation, which dimming and gain leave at 0 and which a
    growing high-contrast object or a histogram crossing a bin edge does not jump.  A cut
    is ``D(t) > min_change`` and ``D(t) > ratio · D̄``, with ``D̄`` the running mean of the
    change (``D̄ ← D̄ + λ (D − D̄)``, ``λ = 1 − exp(−Δt / time_constant)``) over the frames
    that were not cuts.  Motion changes block means gradually; a cut replaces them all at
    once.  The first change measured starts ``D̄``; it is never a cut.  A jump sooner than
    ``min_shot`` s after the last cut is not a cut (a flash or a crash makes a run of jumps).
    Feed ``cut`` to the stateful layers that must not carry a shot's state into the next
    (``object_tracks``, ``ego_motion``).
    A library-calling kernel (OpenCV's area resize).
    """

    name = "scene_cut"
    inputs = {"luminance": Port("frame", "luminance L(t), grey levels 0..255")}
    outputs = {"cut": Port("flag", "true on the first frame of a new shot")}
    state = ("last", "last_hist", "memory")

    class Params(LayerParams):
        ratio: float = param(4.0, gt=1, le=1000, choice=True,
                             doc="a change this many times the running mean is a cut [choice]")
        min_change: float = param(0.25, ge=0, le=10, unit="of the mean level", choice=True,
                                  doc="smallest change that can be a cut [choice]")
        time_constant: float = param(1.0, gt=0, le=3600, unit="s",
                                     doc="time constant of the running mean change")
        statistic: Literal["levels", "correlation"] = param(
            "levels", choice=True,
            doc="the change D: of the brightness-normalised block means and histogram "
                "(levels), or 1 − the correlation of the block means (correlation), which a "
                "high-contrast object growing in the view or a flash of the whole frame "
                "barely moves [choice]")
        min_shot: float = param(0.0, ge=0, le=3600, unit="s", choice=True,
                                doc="shortest shot: a jump sooner than this after a cut is "
                                    "not another cut (a flash, a crash shaking the camera) "
                                    "(0: every jump is a cut) [choice]")

    @classmethod
    def state_shapes(cls, params, context):
        return {"last": ((_GRID[1], _GRID[0]), np.dtype(np.float32)),
                "last_hist": ((_BINS,), np.dtype(np.float32)), "memory": MEMORY}

    @staticmethod
    def constants(params, context):
        return (float(params.ratio), float(params.min_change),
                1.0 - math.exp(-1.0 / (params.time_constant * context.fps)),
                float(params.min_shot) * context.fps, params.statistic == "correlation")

    kernel = scene_cut_kernel
