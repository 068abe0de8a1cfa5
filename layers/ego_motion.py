"""Ego-motion: the camera's own image motion, and the motion left over (not from the thesis)."""

from __future__ import annotations

import math
import threading
from typing import Literal

import cv2
import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param, state_record

_PRESETS = {"ultrafast": cv2.DISOPTICAL_FLOW_PRESET_ULTRAFAST,
            "fast": cv2.DISOPTICAL_FLOW_PRESET_FAST,
            "medium": cv2.DISOPTICAL_FLOW_PRESET_MEDIUM}
_FIT_STEP = 3          # the similarity fit samples every 3rd row and column
_MIN_SIDE = 16          # DIS needs a few pyramid levels; smaller frames get zero flow
# Bytes a pixel that a DIS object keeps between calls (its image pyramids, gradients and
# flow fields from its finest scale up; the medium preset's finest scale is 4x larger and
# it adds variational refinement): the RSS a DIS object kept after calc() on a 3000 x 4000
# frame pair with OpenCV 4.x was 4.6, 14.8 and 52 bytes a pixel, rounded up here.  OpenCV
# does not report its buffers, so they are declared for the memory budget by preset.
_DIS_KEPT = {"ultrafast": 6, "fast": 16, "medium": 56}
_DIS: dict[tuple, object] = {}
_DIS_LOCK = threading.Lock()


def _flow(preset: str, previous: np.ndarray, current: np.ndarray) -> np.ndarray:
    """DIS optical flow from ``previous`` to ``current`` (uint8).  One DIS object per preset
    and frame size is kept for the process (creating one costs ~1 ms, a frame's flow ~0.1 ms);
    the lock keeps two executor threads from sharing it at once.  Keyed by the size too: a
    DIS object that has seen frames of another size gives other flows (so results depended
    on what ran before in the process)."""
    with _DIS_LOCK:
        key = (preset, previous.shape)
        dis = _DIS.get(key)
        if dis is None:
            dis = _DIS[key] = cv2.DISOpticalFlow_create(_PRESETS[preset])
        return dis.calc(previous, current, None)


@njit(cache=True, nogil=True)
def _solve4(m, rhs, out):
    """Solve the 4 × 4 system ``m · out = rhs`` by Gaussian elimination with partial pivoting;
    False (``out`` untouched) when ``m`` is singular.  Written by hand: ``np.linalg`` inside
    Numba needs SciPy's LAPACK, which the core install does not have."""
    a = m.copy()
    b = rhs.copy()
    size = 0.0
    for i in range(4):
        for j in range(4):
            size = max(size, abs(a[i, j]))
    for k in range(4):
        pivot = k
        for i in range(k + 1, 4):
            if abs(a[i, k]) > abs(a[pivot, k]):
                pivot = i
        if abs(a[pivot, k]) <= 1e-12 * size:
            return False
        if pivot != k:
            for j in range(4):
                a[k, j], a[pivot, j] = a[pivot, j], a[k, j]
            b[k], b[pivot] = b[pivot], b[k]
        for i in range(k + 1, 4):
            f = a[i, k] / a[k, k]
            for j in range(k, 4):
                a[i, j] -= f * a[k, j]
            b[i] -= f * b[k]
    x = np.empty(4)
    for i in range(3, -1, -1):
        acc = b[i]
        for j in range(i + 1, 4):
            acc -= a[i, j] * x[j]
        x[i] = acc / a[i, i]
    out[:] = x
    return True


@njit(cache=True, nogil=True)
def fit_similarity(fu, fv, weight, iterations, inlier_px, step, fit_scale, out):
    """Robust least-squares fit of a similarity motion field to a dense flow.

    Model, with (x, y) measured from the frame centre:
    ``u = a·x − b·y + c``, ``v = b·x + a·y + d`` — ``a`` is the expansion (scale − 1),
    ``b`` the rotation, ``(c, d)`` the shift, all per frame.  Iteratively reweighted with
    Tukey's biweight on the residual length (``inlier_px``): independently moving objects
    and parallax get weight 0, so the fit follows the bulk of the textured scene.  Writes
    ``(a, b, c, d)`` into ``out[0:4]``, and into ``out[4]`` the spread of the support: the
    weighted variance of the inlier positions over that of the whole frame (about 1 when the
    fit rests on texture all over the frame, near 0 when it rests on one small patch).
    Written by hand: OpenCV's estimateAffinePartial2D
    wants sparse point pairs (0.7 ms per frame with LK tracking, 8× the dense flow).
    """
    h, w = fu.shape
    cx, cy = 0.5 * (w - 1), 0.5 * (h - 1)
    a = b = c = d = 0.0
    spread = 0.0
    for it in range(iterations + 1):
        s0 = sx = sy = sxx = su = sv = sxu = syv = syu = sxv = 0.0
        for i in range(0, h, step):
            y = i - cy
            for j in range(0, w, step):
                wt = weight[i, j]
                if wt <= 0.0:
                    continue
                x = j - cx
                u = fu[i, j]
                v = fv[i, j]
                if it > 0:
                    ru = u - (a * x - b * y + c)
                    rv = v - (b * x + a * y + d)
                    r2 = (ru * ru + rv * rv) / (inlier_px * inlier_px)
                    if r2 >= 1.0:
                        continue
                    k = 1.0 - r2
                    wt *= k * k
                s0 += wt
                sx += wt * x
                sy += wt * y
                sxx += wt * (x * x + y * y)
                su += wt * u
                sv += wt * v
                sxu += wt * x * u
                syv += wt * y * v
                syu += wt * y * u
                sxv += wt * x * v
        if s0 <= 1e-9:
            spread = 0.0
            break
        mx, my = sx / s0, sy / s0
        spread = (sxx / s0 - mx * mx - my * my) / ((w * w + h * h) / 12.0)
        # normal equations of the 4-parameter model (unknowns a, b, c, d)
        m = np.array([[sxx, 0.0, sx, sy],
                      [0.0, sxx, -sy, sx],
                      [sx, -sy, s0, 0.0],
                      [sy, sx, 0.0, s0]])
        rhs = np.array([sxu + syv, sxv - syu, su, sv])
        if not fit_scale:          # a rigid field: the expansion a is held at 0
            m[0, :] = 0.0
            m[:, 0] = 0.0
            m[0, 0] = 1.0
            rhs[0] = 0.0
        p = np.empty(4)
        if not _solve4(m, rhs, p):
            break
        a, b, c, d = p[0], p[1], p[2], p[3]
    out[0] = a
    out[1] = b
    out[2] = c
    out[3] = d
    out[4] = spread


@njit(cache=True, nogil=True)
def residual_flow(fu, fv, p, compensate, ru, rv):
    """The flow minus the fitted similarity field (or the flow itself)."""
    h, w = fu.shape
    cx, cy = 0.5 * (w - 1), 0.5 * (h - 1)
    for i in range(h):
        y = i - cy
        for j in range(w):
            if compensate:
                x = j - cx
                ru[i, j] = fu[i, j] - (p[0] * x - p[1] * y + p[2])
                rv[i, j] = fv[i, j] - (p[1] * x + p[0] * y + p[3])
            else:
                ru[i, j] = fu[i, j]
                rv[i, j] = fv[i, j]


def _aligned_empty(shape: tuple[int, ...]) -> np.ndarray:
    """An uninitialised float32 array whose data starts on a 64-byte boundary."""
    size = math.prod(shape) * 4
    raw = np.empty(size + 64, np.uint8)
    start = -raw.ctypes.data % 64
    return raw[start:start + size].view(np.float32).reshape(shape)


def _texture_weight(frame: np.ndarray, gain: float, noise_floor: float = 0.0) -> np.ndarray:
    """Confidence of the flow at each pixel: gradient magnitude / gain, capped at 1.  With a
    ``noise_floor`` k > 0 the magnitude first loses k times the Sobel response that the
    frame's own noise gives (k · √12 · σ_n, σ_n from :func:`noise_level`), so that sensor
    noise on a plain surface carries no flow.  The magnitude is written into a
    64-byte-aligned array: OpenCV's ``magnitude`` rounds the pixels before its output's
    first 32-byte boundary otherwise than the rest, so into an array of its own making the
    last bit of a pixel depended on where the heap put it."""
    gx = cv2.Sobel(frame, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(frame, cv2.CV_32F, 0, 1, ksize=3)
    magnitude = cv2.magnitude(gx, gy, _aligned_empty(gx.shape))
    if noise_floor > 0.0:
        magnitude -= np.float32(noise_floor * _SOBEL_NOISE_GAIN * noise_level(frame))
        np.maximum(magnitude, np.float32(0.0), out=magnitude)
    return np.minimum(magnitude * np.float32(1.0 / gain), np.float32(1.0))


# the standard deviation of one Sobel component (weights 1 2 1 / −1 −2 −1) on white noise
# of unit standard deviation: √(2 · (1 + 4 + 1))
_SOBEL_NOISE_GAIN = math.sqrt(12.0)
# the mask whose response is blind to planes and edges' first order: its response to white
# noise of σ has standard deviation 6 σ (Immerkær 1996, "Fast noise variance estimation")
_NOISE_MASK = np.array([[1, -2, 1], [-2, 4, -2], [1, -2, 1]], np.float32)


def noise_level(frame: np.ndarray) -> float:
    """The frame's noise σ in grey levels: the median absolute response of Immerkær's mask,
    divided by 6 and by 0.6745 (a normal variable's median absolute value in σ).  The
    median, not Immerkær's mean, so that edges and texture over less than half of the frame
    do not count as noise; written here because OpenCV estimates no noise level."""
    response = cv2.filter2D(frame, cv2.CV_32F, _NOISE_MASK, borderType=cv2.BORDER_REFLECT)
    inner = np.abs(response[1:-1, 1:-1] if min(frame.shape) > 2 else response).ravel()
    # np.median's own value (the mean of the two middle values for an even count), by one
    # partition: np.median's overhead was most of this function's time at 96 x 128
    k = inner.size // 2
    if inner.size % 2:
        middle = np.partition(inner, k)[k]
    else:
        middle = np.mean(np.partition(inner, (k - 1, k))[k - 1:k + 1])
    return float(middle) / (6.0 * 0.6745)


# The numbers the layer keeps from frame to frame (float64, as the fit computes them).
MEMORY = state_record(
    started=np.float64,          # 1 once the first frame was seen, else 0
    typical_change=np.float64,   # running mean |ΔL| of new frames (−1: none measured yet)
    span=np.float64,             # frame intervals since the last new frame
    scale=np.float64,            # the last new frame's fitted a, b, c, d, held on a repeat
    rotation=np.float64,
    shift_x=np.float64,
    shift_y=np.float64,
    ego_scale=np.float64,        # running mean of the fitted expansion (the ego-motion part)
    ego_scale_started=np.float64)  # 1 once ego_scale holds an estimate, else 0


def _hold(current, u, v, weight, warped, scale, rotation, shift_x, shift_y, repeat,
          last_u, last_v, last_w, memory):
    """The outputs of a frame that measures no motion: the last estimate, held."""
    u[...], v[...], weight[...] = last_u, last_v, last_w
    warped[...] = current
    scale[0], rotation[0] = memory.scale, memory.rotation
    shift_x[0], shift_y[0] = memory.shift_x, memory.shift_y
    repeat[0] = True


def ego_motion_kernel(luminance, cut, u, v, weight, warped, scale, rotation, shift_x, shift_y,
                      repeat, last, last_u, last_v, last_w, memory,
                      preset, gain, iterations, inlier_px, repeat_ratio, compensate, fit_scale,
                      scale_rate, support_spread, noise_floor):
    current = np.clip(luminance, 0.0, 255.0).astype(np.float32)
    if cut[0] and memory.started != 0.0:
        # a new shot (or a flash that changes the whole frame): no motion is measured across
        # it.  The last estimate holds, as on a repeated frame; the next flow is measured
        # from this frame, inside the new shot, whose typical change is measured afresh.
        # The slow ego-motion expansion is kept: night lights and tunnel lamps also pass for
        # cuts, and restarting it from one frame's fit there costs more than a true cut's
        # first frames do
        memory.typical_change = -1.0
        _hold(current, u, v, weight, warped, scale, rotation, shift_x, shift_y, repeat,
              last_u, last_v, last_w, memory)
        last[...] = current
        memory.span = 1.0
        return
    if memory.started == 0.0:                              # the first frame: nothing moved
        last[...] = current
        memory.started, memory.typical_change, memory.span = 1.0, -1.0, 1.0
        for out in (u, v, last_u, last_v):
            out[...] = 0.0
        weight[...] = _texture_weight(current, gain, noise_floor)
        last_w[...] = weight
        warped[...] = current
        scale[0] = rotation[0] = shift_x[0] = shift_y[0] = 0.0
        repeat[0] = True               # no motion has been measured yet
        return
    change = cv2.norm(current, last, cv2.NORM_L1) / current.size
    typical = memory.typical_change
    if typical > 0.0 and change < repeat_ratio * typical:
        # a repeated (or nearly repeated) frame, as frame-rate conversion leaves in many
        # clips: nothing new was seen, so the last motion estimate holds
        memory.span += 1.0
        _hold(current, u, v, weight, warped, scale, rotation, shift_x, shift_y, repeat,
              last_u, last_v, last_w, memory)
        return
    memory.typical_change = change if typical < 0.0 else 0.9 * typical + 0.1 * change
    gap = memory.span
    memory.span = 1.0
    h, w = current.shape
    if h < _MIN_SIDE or w < _MIN_SIDE:
        flow = np.zeros((h, w, 2), np.float32)
    else:
        flow = _flow(preset, last.astype(np.uint8), current.astype(np.uint8))
    fu = np.ascontiguousarray(flow[..., 0]) / np.float32(gap)   # per frame interval
    fv = np.ascontiguousarray(flow[..., 1]) / np.float32(gap)
    weight[...] = _texture_weight(current, gain, noise_floor)
    fit = np.zeros(5)
    fit_similarity(fu, fv, weight, iterations, inlier_px, _FIT_STEP, fit_scale, fit)
    p = fit[:4].copy()
    if support_spread > 0.0:
        # a fit resting on one patch of texture (an object on a plain background) measures
        # that object's motion, not the camera's: trust it in proportion to its spread
        # (none below half of support_spread, fully from support_spread on)
        p *= min(1.0, max(0.0, 2.0 * fit[4] / support_spread - 1.0))
    # the car's speed changes slowly, an object's approach quickly: only the slow part of the
    # fitted expansion is taken for ego-motion (warm start at the first estimate)
    memory.ego_scale = p[0] if memory.ego_scale_started == 0.0 else \
        memory.ego_scale + scale_rate * (p[0] - memory.ego_scale)
    memory.ego_scale_started = 1.0
    p[0] = min(p[0], memory.ego_scale)
    residual_flow(fu, fv, p, compensate, u, v)
    # the last frame moved into the current frame's coordinates by the fitted field
    cx, cy = 0.5 * (w - 1), 0.5 * (h - 1)
    a, b = p[0] * gap, p[1] * gap
    m = np.array([[1.0 + a, -b, 0.0], [b, 1.0 + a, 0.0]])
    m[0, 2] = p[2] * gap + cx - (1.0 + a) * cx + b * cy
    m[1, 2] = p[3] * gap + cy - b * cx - (1.0 + a) * cy
    warped[...] = cv2.warpAffine(last, m, (w, h), flags=cv2.INTER_LINEAR,
                                 borderMode=cv2.BORDER_REPLICATE)
    scale[0], rotation[0], shift_x[0], shift_y[0] = p[0], p[1], p[2], p[3]
    memory.scale, memory.rotation, memory.shift_x, memory.shift_y = p[0], p[1], p[2], p[3]
    repeat[0] = False
    last[...] = current
    last_u[...], last_v[...], last_w[...] = u, v, weight


class EgoMotion(Layer):
    """Ego-motion compensation (not from the thesis; for real dashcam video): what the
    camera's own motion explains, and the motion left over.

    Dense optical flow from the last new frame to this one (DIS, Kroeger et al. 2016, from
    OpenCV) is fitted by a similarity field ``u = a·x − b·y + c``, ``v = b·x + a·y + d`` about
    the frame centre (expansion ``a``, rotation ``b``, shift ``(c, d)``, per frame), by
    least squares weighted with the image's texture and reweighted with Tukey's biweight
    (``inlier_px``), so that the bulk of the scene — not a large moving object — sets it.
    Outputs: the residual flow ``u, v`` (px/frame; the flow itself with
    ``compensate: false``), its confidence ``weight`` (gradient magnitude / ``texture_gain``,
    at most 1; with ``noise_floor`` k the magnitude first loses k · √12 · σ_n, the Sobel
    response of the frame's own noise σ_n, so that sensor noise on a plain surface carries
    no flow), ``warped`` (the last frame moved by the fitted field, for an
    ego-motion-compensated photoreceptor difference), the fitted parameters and ``repeat``.

    The first frame has no motion to measure and is flagged as a repeat, so that what
    adapts to the flow starts from the first measured flow.  Repeated frames: a frame
    whose mean |ΔL| is below ``repeat_ratio`` × the running typical
    change is a repeat (frame-rate conversion leaves one every few frames in many dashcam
    clips; 8 % of the crash clips' frames).  It holds the last estimate with ``repeat``
    true, and the next new frame's flow is divided by the frames it spans.  On a ``cut``
    (from ``scene_cut``) no motion is measured across the cut either: the last estimate holds
    with ``repeat`` true, the next flow is measured from the cut's frame, and the typical
    change is measured afresh in the new shot.  A library-calling kernel: graphs using it run
    on the step-by-step executor.
    """

    name = "ego_motion"
    inputs = {"luminance": Port("frame", "luminance L(t), grey levels 0..255"),
              "cut": Port("flag", "true on a scene cut: no motion is measured across it; "
                                  "the last estimate holds, as on a repeat", optional=True)}
    outputs = {"u": Port("frame", "residual flow, x component, px/frame"),
               "v": Port("frame", "residual flow, y component, px/frame"),
               "weight": Port("frame", "confidence of the flow (texture), 0..1"),
               "warped": Port("frame", "the last new frame moved by the fitted field"),
               "scale": Port("scalar", "fitted expansion a (scale − 1) per frame"),
               "rotation": Port("scalar", "fitted rotation b, rad/frame"),
               "shift_x": Port("scalar", "fitted shift c, px/frame"),
               "shift_y": Port("scalar", "fitted shift d, px/frame"),
               "repeat": Port("flag", "true on a repeated frame")}
    state = ("last", "last_u", "last_v", "last_w", "memory")

    class Params(LayerParams):
        preset: Literal["ultrafast", "fast", "medium"] = param(
            "ultrafast", doc="DIS optical-flow preset (OpenCV)")
        texture_gain: float = param(40.0, gt=0, unit="grey levels/px",
                                    doc="gradient magnitude at which the flow is fully trusted")
        iterations: int = param(4, ge=0, le=50, doc="reweighting passes of the robust fit")
        inlier_px: float = param(1.0, gt=0, unit="px/frame",
                                 doc="Tukey biweight scale: residuals beyond it get weight 0")
        repeat_ratio: float = param(0.3, ge=0, lt=1, choice=True,
                                    doc="a frame changing less than this fraction of the "
                                        "typical change is a repeat [choice: 0.3]")
        compensate: bool = param(True, doc="subtract the fitted field (false: raw flow, "
                                           "the ablation)")
        fit_scale: bool = param(True, choice=True,
                                doc="fit the expansion a too (false: rotation and shift "
                                    "only, so an expanding object is never taken for the "
                                    "camera's motion) [choice]")
        scale_tau: float = param(3.0, ge=0, le=3600, unit="s", choice=True,
                                 doc="time constant of the ego-motion expansion: the fitted "
                                     "expansion is capped by its running mean, so a sudden "
                                     "one (an object filling the view) stays in the residual "
                                     "(0: the frame's own fit) [choice: 3 s]")
        support_spread: float = param(0.25, ge=0, le=2, choice=True,
                                      doc="spread of the fit's support (inlier variance / "
                                          "frame's) from which the fit is fully trusted; "
                                          "none below half of it (0: always trusted). The "
                                          "crash clips' fits spread 0.13-1 (median 0.35-0.99), "
                                          "a loom on a plain background's 0.01-0.19 [choice]")
        noise_floor: float = param(0.0, ge=0, le=20, choice=True,
                                   doc="texture below this many times the Sobel response of "
                                       "the frame's own noise (σ from its median Laplacian) "
                                       "gives the flow no weight (0: off, the plain gradient "
                                       "magnitude) [choice]")

    @classmethod
    def state_shapes(cls, params, context):
        frame = ((context.height, context.width), np.dtype(np.float32))
        return {"last": frame, "last_u": frame, "last_v": frame, "last_w": frame,
                "memory": MEMORY}

    @classmethod
    def scratch_bytes(cls, params, context):
        # at the texture weight, the most at once, in bytes a pixel: the float32 frame (4),
        # the flow (8), its two components (4 + 4) and the Sobel gradients, magnitude and
        # capped weight (16); 4 more on top while a component is divided by the gap
        return 40 * context.n_cell

    @classmethod
    def kept_bytes(cls, params, context):
        return _DIS_KEPT[params.preset] * context.n_cell

    kernel = ego_motion_kernel

    @staticmethod
    def constants(params, context):
        return (params.preset, float(params.texture_gain), int(params.iterations),
                float(params.inlier_px), float(params.repeat_ratio), bool(params.compensate),
                bool(params.fit_scale),
                1.0 - math.exp(-1.0 / (params.scale_tau * context.fps))
                if params.scale_tau > 0 else 1.0, float(params.support_spread),
                float(params.noise_floor))
