"""Object tracks: moving regions of the residual flow, tracked, with their time to contact
and their miss distance (not from the thesis)."""

from __future__ import annotations

import math

import cv2
import numpy as np

from loomgraph import Layer, LayerParams, Port, param, state_record
from ._collision_course import approach_risk

# the columns of the track table (one row per track)
(_LIVE, _AGE, _MISSED, _X0, _Y0, _X1, _Y1, _CX, _CY, _LOGS, _RATE, _DIV, _VX, _VY,
 _EDGE, _N) = range(16)
_MIN_WEIGHT = 0.05      # smoothed flow confidence below which a pixel has no usable flow
# the numbers kept from frame to frame
MEMORY = state_record(
    span=np.float64,    # frame intervals since the last new frame (1 at the start)
    seen=np.float64)    # 1 once a new frame was measured, else 0


def _change_mask(current, warped, change):
    """Pixels whose ego-motion-compensated change |L(t) − L̂(t−1)| (L̂: the last frame moved
    by the camera's fitted motion) exceeds ``change`` × its median over the frame, closed
    by a 5 × 5 square (an object's moving edges fill its area)."""
    diff = cv2.absdiff(current.astype(np.float32), warped.astype(np.float32))
    level = max(float(np.median(diff)), 1.0)
    mask = (diff > change * level).astype(np.uint8)
    mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, np.ones((5, 5), np.uint8))
    return mask


def _regions(u, v, weight, expansion, fps, sigma, min_speed, min_expansion, min_area,
             change_mask=None):
    """The candidate objects of one frame: connected regions where the smoothed residual
    flow is faster than ``min_speed`` (px/s) or expands faster than ``min_expansion``
    (1/s).  Returns one row per region: box x0, y0, x1, y1 (px), and the flow's
    confidence-weighted moments inside it — mean flow (ū, v̄) px/frame, centre (x̄, ȳ) and
    the least-squares expansion slope a = Σw[(x−x̄)(u−ū) + (y−ȳ)(v−v̄)] / Σw[(x−x̄)² + (y−ȳ)²]
    (1/frame)."""
    h, w = u.shape
    fields = cv2.GaussianBlur(np.dstack((weight, weight * u, weight * v)), (0, 0), sigma)
    sw = fields[..., 0]
    usable = sw > _MIN_WEIGHT
    safe = np.maximum(sw, _MIN_WEIGHT)
    speed = fps * np.hypot(fields[..., 1] / safe, fields[..., 2] / safe)
    mask = usable & ((speed > min_speed) | (expansion > min_expansion))
    if change_mask is not None:
        mask |= change_mask.astype(bool)
    mask = cv2.morphologyEx(mask.astype(np.uint8), cv2.MORPH_OPEN,
                            np.ones((3, 3), np.uint8))
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    keep = np.flatnonzero(stats[1:, cv2.CC_STAT_AREA] >= min_area) + 1
    if keep.size == 0:
        return np.zeros((0, 10)), labels
    # confidence-weighted moments of the raw residual flow in each region (np.bincount
    # sums per label; no per-region loop over pixels)
    flat = np.flatnonzero(labels)
    lab = labels.ravel()[flat]
    wt = weight.ravel()[flat].astype(np.float64)
    y, x = np.divmod(flat, w)
    x, y = x.astype(np.float64), y.astype(np.float64)
    uu, vv = u.ravel()[flat].astype(np.float64), v.ravel()[flat].astype(np.float64)

    def total(values):
        return np.bincount(lab, weights=values, minlength=count)[keep]

    s0 = np.maximum(total(wt), 1e-9)
    mx, my = total(wt * x) / s0, total(wt * y) / s0
    mu, mv = total(wt * uu) / s0, total(wt * vv) / s0
    sxx = total(wt * (x * x + y * y)) / s0 - mx * mx - my * my
    sxu = total(wt * (x * uu + y * vv)) / s0 - mx * mu - my * mv
    slope = sxu / np.maximum(sxx, 1e-9)
    st = stats[keep]
    x0, y0 = st[:, cv2.CC_STAT_LEFT], st[:, cv2.CC_STAT_TOP]
    return np.column_stack((x0, y0, x0 + st[:, cv2.CC_STAT_WIDTH],
                            y0 + st[:, cv2.CC_STAT_HEIGHT], mu, mv, mx, my, slope,
                            keep)), labels


def _iou(a, b):
    """Intersection over union of two boxes (x0, y0, x1, y1)."""
    iw = min(a[2], b[2]) - max(a[0], b[0])
    ih = min(a[3], b[3]) - max(a[1], b[1])
    if iw <= 0 or ih <= 0:
        return 0.0
    inter = iw * ih
    return inter / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter)


def _risk(tracks, horizon, max_miss, min_age, size_weight):
    """Per track: (risk, τ, miss).  τ = 1 / e s with e the track's expansion rate (1/s),
    a mix of its size growth and its flow divergence; miss = |ẋ| τ / width, the lateral
    offset at contact in the object's own widths (larger of x and y)."""
    out = []
    for t in tracks:
        if t[_LIVE] == 0.0 or t[_EDGE]:
            out.append((0.0, math.inf, math.inf))
            continue
        rate = size_weight * t[_RATE] + (1.0 - size_weight) * t[_DIV]
        if rate <= 0.0:
            out.append((0.0, math.inf, math.inf))
            continue
        tau = 1.0 / rate
        width = max(t[_X1] - t[_X0], 1.0)
        height = max(t[_Y1] - t[_Y0], 1.0)
        miss = max(abs(t[_VX]) * tau / width, abs(t[_VY]) * tau / height)
        steady = min(1.0, t[_AGE] / min_age) if min_age > 0 else 1.0
        out.append((approach_risk(tau, miss, horizon, max_miss) * steady, tau, miss))
    return out


def _feature_scales(last, current, labels, wanted, max_points):
    """Scale change of each wanted region (label) from ``last`` to ``current``.  Corners
    (Shi-Tomasi) of the current frame inside the regions are followed back to the last
    frame by pyramidal Lucas-Kanade (OpenCV, one call for all regions), kept when the
    forward track returns within 0.5 px; a region's scale is the median log-ratio of its
    points' pairwise distances now / before (robust to a few wrong tracks).  Returns
    {label: ln scale} for the regions with at least 4 points."""
    if not wanted:
        return {}
    grown = cv2.dilate(labels.astype(np.uint16), np.ones((3, 3), np.uint8))
    mask = np.isin(grown, wanted).astype(np.uint8) * 255
    points = cv2.goodFeaturesToTrack(current, max_points * len(wanted), 0.01, 2, mask=mask)
    if points is None or len(points) < 4:
        return {}
    before, ok, _ = cv2.calcOpticalFlowPyrLK(current, last, points, None, winSize=(9, 9),
                                             maxLevel=2)
    again, ok2, _ = cv2.calcOpticalFlowPyrLK(last, current, before, None, winSize=(9, 9),
                                            maxLevel=2)
    good = (ok[:, 0] == 1) & (ok2[:, 0] == 1) & \
        (np.linalg.norm((again - points)[:, 0], axis=1) < 0.5)
    q, p = points[good, 0].astype(np.float64), before[good, 0].astype(np.float64)
    h, w = labels.shape
    owner = grown[np.clip(np.round(q[:, 1]).astype(int), 0, h - 1),
                  np.clip(np.round(q[:, 0]).astype(int), 0, w - 1)]
    scales = {}
    for label in wanted:
        mine = owner == label
        if mine.sum() < 4:
            continue
        a, b = q[mine], p[mine]
        i, j = np.triu_indices(len(a), 1)
        then = np.hypot(*(b[i] - b[j]).T)
        now = np.hypot(*(a[i] - a[j]).T)
        wide = then > 3.0
        if wide.sum() >= 3:
            scales[label] = float(np.median(np.log(now[wide] / then[wide])))
    return scales


def object_tracks_kernel(u, v, weight, expansion, scale, luminance, warped, repeat, cut,
                         risk, ttc, miss, bearing_x, bearing_y,
                         tracks, memory, last,
                         fps, sigma, min_speed, min_expansion, min_area, min_iou, smooth,
                         keep_for, horizon, max_miss, min_age, size_weight, max_points, edge, change):
    h, w = u.shape
    current = np.clip(luminance, 0, 255).astype(np.uint8)
    if cut[0]:
        tracks[...] = 0.0            # a new scene: nothing seen before it is the same object
        memory.span = 1.0
        last[...] = current
        memory.seen = 1.0
    if repeat[0] or cut[0]:
        memory.span += 0.0 if cut[0] else 1.0
        _write_best(tracks, risk, ttc, miss, bearing_x, bearing_y, w, h,
                    horizon, max_miss, min_age, size_weight, cut[0])
        return
    gap = max(memory.span, 1.0)
    memory.span = 1.0
    previous = last.copy()
    last[...] = current
    seen = memory.seen > 0.0
    memory.seen = 1.0
    dt = gap / fps
    k = 1.0 - math.exp(-dt / smooth)          # the per-track filters' step, time constant
    regions, labels = _regions(u, v, weight, expansion, fps, sigma, min_speed, min_expansion,
                       min_area, _change_mask(current, warped, change) if change > 0 else None)
    a_ego = float(scale[0])
    cx, cy = 0.5 * (w - 1), 0.5 * (h - 1)
    taken = np.zeros(len(tracks), bool)
    # the largest regions first (at most two per track slot)
    order = sorted(range(len(regions)),
                   key=lambda r: -(regions[r, 2] - regions[r, 0]) * (regions[r, 3] - regions[r, 1]))
    order = order[:2 * len(tracks)]
    matched = []
    for r in order:
        box = regions[r, :4]
        mu, mv, mx, my, slope = regions[r, 4:9]
        # rotation-compensated velocity of the object (px/s): the residual plus the ego
        # expansion's share at its position; and its expansion rate (1/s)
        vx = fps * (mu + a_ego * (mx - cx))
        vy = fps * (mv + a_ego * (my - cy))
        div = fps * (slope + a_ego)
        logs = 0.5 * math.log(max((box[2] - box[0]) * (box[3] - box[1]), 1.0))
        best, best_iou = -1, min_iou
        for i, t in enumerate(tracks):
            if t[_LIVE] and not taken[i]:
                overlap = _iou(box, t[_X0:_Y1 + 1])
                if overlap > best_iou:
                    best, best_iou = i, overlap
        if best < 0:
            free = np.flatnonzero(tracks[:, _LIVE] == 0.0)
            if free.size == 0:
                continue
            best = free[0]
            t = tracks[best]
            t[:] = 0.0
            t[_LIVE] = 1.0
            t[_X0:_Y1 + 1] = box
            t[_CX], t[_CY], t[_LOGS] = mx, my, logs
            t[_DIV], t[_VX], t[_VY] = div, vx, vy
        else:
            t = tracks[best]
            t[_AGE] += dt
            matched.append((best, int(regions[r, 9])))
            t[_X0:_Y1 + 1] = box
            t[_CX] += k * (mx - t[_CX])
            t[_CY] += k * (my - t[_CY])
            if max_points == 0:
                # alpha-beta filter on the log box size: its rate is ṡ/s (1/s)
                predicted = t[_LOGS] + t[_RATE] * dt
                err = logs - predicted
                t[_LOGS] = predicted + k * err
                t[_RATE] += k * k * err / dt
            t[_DIV] += k * (div - t[_DIV])
            t[_VX] += k * (vx - t[_VX])
            t[_VY] += k * (vy - t[_VY])
        # an object cut by the frame's side or top edge: its box and its flow (partly
        # taken for the camera's) do not show its size
        t[_EDGE] = float(box[0] <= 0 or box[1] <= 0 or box[2] >= w) if edge else 0.0
        t[_MISSED] = 0.0
        taken[best] = True
    if max_points > 0 and seen and matched:
        # the size growth of the continued tracks from their regions' feature points
        scales = _feature_scales(previous, current, labels, [m for _, m in matched],
                                 max_points)
        for i, label in matched:
            if label in scales:
                tracks[i, _RATE] += k * (scales[label] / dt - tracks[i, _RATE])
    for i, t in enumerate(tracks):
        if t[_LIVE] and not taken[i]:
            t[_MISSED] += dt
            if t[_MISSED] > keep_for:
                t[:] = 0.0
    _write_best(tracks, risk, ttc, miss, bearing_x, bearing_y, w, h,
                horizon, max_miss, min_age, size_weight, False)


def _write_best(tracks, risk, ttc, miss, bearing_x, bearing_y, w, h,
                horizon, max_miss, min_age, size_weight, quiet):
    scores = _risk(tracks, horizon, max_miss, min_age, size_weight)
    i = max(range(len(scores)), key=lambda j: scores[j][0])
    r, tau, m = scores[i]
    if quiet or r <= 0.0:
        risk[0], ttc[0], miss[0] = 0.0, math.inf, math.inf
        bearing_x[0] = bearing_y[0] = -1.0          # nowhere
        return
    t = tracks[i]
    risk[0], ttc[0], miss[0] = r, tau, m
    bearing_x[0] = (t[_CX] + 0.5) / w
    bearing_y[0] = (t[_CY] + 0.5) / h


class ObjectTracks(Layer):
    """Object tracks (not from the thesis): the moving objects of the ego-motion-compensated
    residual flow, tracked, each with its time to contact and its miss distance; the
    output is the most threatening one.

    Segmentation: the residual flow (:class:`ego_motion`'s ``u, v, weight``) is smoothed by
    normalised convolution with a Gaussian of σ = ``sigma`` × the frame width; pixels faster
    than ``min_speed`` frame widths/s, or expanding faster than ``min_expansion`` 1/s
    (:class:`looming_cue`'s ``expansion``), or whose compensated change ``|L(t) − L̂(t−1)|``
    (``warped``: the last frame moved by the camera's motion) exceeds ``change`` × its
    median (closed by a 5 × 5 square), after a 3 × 3 opening, form connected regions
    (OpenCV); regions under ``min_area`` of the frame are dropped, the largest
    2 × ``max_tracks`` kept.
    Tracking: a region continues the live track its box overlaps most (IoU ≥ ``min_iou``),
    else starts one; a track not seen for ``keep_for`` s ends.  Per track, with the filter
    step ``k = 1 − exp(−Δt / smooth)``:

    * its expansion rate e (1/s) two ways: the growth of its size ``ṡ/s`` — the median
      log-ratio of the pairwise distances of its corners (Shi–Tomasi) followed by
      Lucas–Kanade from the last frame, forward–backward checked (``max_points`` per track;
      ``max_points: 0``: an alpha-beta filter on the log of ``√(box area)``) — and the
      divergence of its own flow,
      ``e_div = fps · (a + a_ego)`` with ``a`` the least-squares expansion slope of the
      residual flow inside it and ``a_ego`` the camera's fitted expansion;
      ``e = size_weight · ṡ/s + (1 − size_weight) · e_div``, and the time to contact
      ``τ = 1 / e`` s;
    * its rotation-compensated image velocity ``ẋ = fps · (ū + a_ego · (x̄ − c_x))`` px/s;
      the lateral offset at contact, in its own widths, is ``m = |ẋ| τ / width`` (the
      same for y, the larger kept): an object holding its bearing (m ≈ 0) is on a
      collision course, one sliding outwards passes (m > 1).

    An object cut by the frame's side or top edge (``edge``) carries no risk: its box
    and its flow, partly taken for the camera's, do not show its size.
    The risk of a track is ``(1 − τ / horizon)+ · (1 − (m / max_miss)²)+ · min(1, age /
    min_age)``; the outputs are the largest risk, that track's ``ttc`` (s) and ``miss``,
    and its centre as ``bearing_x, bearing_y`` (fractions of the frame's width and height;
    −1 with no risk).  Tracks update on new frames only (Δt spans the repeats before
    them); a ``cut`` (a new scene) ends every track and gives risk 0.  A library-calling
    kernel (OpenCV's blur, morphology, connected components, corners and Lucas–Kanade;
    the association and the filters are a few lines of bookkeeping no library holds).
    """

    name = "object_tracks"
    inputs = {"u": Port("frame", "residual flow, x component, px/frame"),
              "v": Port("frame", "residual flow, y component, px/frame"),
              "weight": Port("frame", "confidence of the flow, 0..1"),
              "expansion": Port("frame", "local expansion rate, 1/s", optional=True),
              "scale": Port("scalar", "the camera's fitted expansion per frame",
                            optional=True),
              "luminance": Port("frame", "luminance, grey levels 0..255 (feature tracks)",
                                optional=True),
              "warped": Port("frame", "the last frame moved by the camera's motion",
                             optional=True),
              "repeat": Port("flag", "true on a repeated frame (no update)", optional=True),
              "cut": Port("flag", "true on a scene cut (every track ends)", optional=True)}
    outputs = {"risk": Port("scalar", "collision risk of the most threatening track, 0..1"),
               "ttc": Port("scalar", "its time to contact τ, s (+inf: none)"),
               "miss": Port("scalar", "its lateral offset at contact, object widths"),
               "bearing_x": Port("scalar", "its centre, fraction of the frame width (−1: none)"),
               "bearing_y": Port("scalar", "its centre, fraction of the frame height (−1: none)")}
    state = ("tracks", "memory", "last")

    class Params(LayerParams):
        sigma: float = param(0.025, gt=0, le=1, unit="frame widths", choice=True,
                             doc="smoothing scale of the residual flow [choice]")
        min_speed: float = param(0.05, ge=0, unit="frame widths/s", choice=True,
                                 doc="residual speed from which a pixel moves [choice]")
        min_expansion: float = param(0.5, ge=0, unit="1/s", choice=True,
                                     doc="expansion rate from which a pixel looms [choice]")
        min_area: float = param(0.001, ge=0, le=1, unit="frame areas", choice=True,
                                doc="smallest region that is an object [choice]")
        min_iou: float = param(0.1, ge=0, lt=1, choice=True,
                               doc="box overlap that continues a track [choice]")
        smooth: float = param(0.1, gt=0, le=60, unit="s", choice=True,
                              doc="time constant of the per-track filters [choice]")
        keep_for: float = param(0.2, ge=0, le=60, unit="s", choice=True,
                                doc="a track unseen this long ends [choice]")
        horizon: float = param(3.0, gt=0, le=60, unit="s",
                               doc="time to contact from which a track is a risk")
        max_miss: float = param(1.0, ge=0, le=1000, unit="object widths",
                                doc="offset at contact beyond which an object passes "
                                    "(0: no course test, the ablation)")
        min_age: float = param(0.1, ge=0, le=60, unit="s",
                               doc="age at which a track's risk is full (persistence)")
        size_weight: float = param(0.5, ge=0, le=1,
                                   doc="share of the size growth in the expansion rate "
                                       "(the rest: the flow divergence)")
        max_tracks: int = param(8, ge=1, le=256, doc="tracks kept at once")
        max_points: int = param(40, ge=0, le=1000,
                                doc="feature points per track for its size growth (0: the "
                                    "growth of its box instead)")
        change: float = param(3.0, ge=0, le=1000, choice=True,
                              doc="pixels whose compensated change |L − L̂| exceeds this "
                                  "many times its median also move (0: flow only) [choice]")
        edge: bool = param(True, doc="no risk from an object cut by the frame's side or top "
                                     "edge (false: the ablation)")

    @classmethod
    def initial_state(cls, params, context):
        memory = np.zeros(*MEMORY)
        memory["span"] = 1.0
        return {"tracks": np.zeros((int(params.max_tracks), _N)), "memory": memory,
                "last": np.zeros((context.height, context.width), np.uint8)}

    @staticmethod
    def constants(params, context):
        w, h = context.width, context.height
        return (float(context.fps), float(params.sigma) * w, float(params.min_speed) * w,
                float(params.min_expansion), float(params.min_area) * w * h,
                float(params.min_iou), float(params.smooth), float(params.keep_for),
                float(params.horizon), float(params.max_miss), float(params.min_age),
                float(params.size_weight), int(params.max_points), bool(params.edge),
                float(params.change))

    kernel = object_tracks_kernel
