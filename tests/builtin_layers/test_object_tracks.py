import math

import numpy as np

from loomgraph.layers.object_tracks import ObjectTracks

from ._stepper import Stepper

SIZE = (48, 64)
FPS = 30.0


def _frame(cx, cy, radius):
    """A checkered disk (texture for the feature points) on a plain grey background, and
    its flow mask."""
    ys, xs = np.mgrid[0:SIZE[0], 0:SIZE[1]]
    inside = (xs - cx) ** 2 + (ys - cy) ** 2 <= radius ** 2
    cells = ((np.floor((xs - cx) / (radius / 3)) + np.floor((ys - cy) / (radius / 3))) % 2)
    lum = np.where(inside, 40.0 + 160.0 * cells, 128.0).astype(np.float32)
    return lum, inside


def _run(motion, frames=24, cut_at=None):
    """Steps object_tracks on a disk that grows by 6 % a frame about its centre
    (``loom``), or slides sideways at 2 px/frame (``slide``); the residual flow is the
    disk's own motion.  Returns the outputs of every frame."""
    step = Stepper(ObjectTracks, size=SIZE, fps=FPS)
    cx, cy, r = 32.0, 24.0, 5.0
    ys, xs = np.mgrid[0:SIZE[0], 0:SIZE[1]].astype(np.float32)
    rows = []
    lum, inside = _frame(cx, cy, r)
    for t in range(frames):
        if motion == "loom":
            a, shift = 0.06, 0.0
        else:
            a, shift = 0.0, 2.0
        r *= 1.0 + a
        cx += shift
        lum, inside = _frame(cx, cy, r)
        u = np.where(inside, a * (xs - cx) + shift, 0.0).astype(np.float32)
        v = np.where(inside, a * (ys - cy), 0.0).astype(np.float32)
        weight = np.ones(SIZE, np.float32)
        no = np.array([False])
        cut = np.array([t == cut_at])
        outs = step(u, v, weight, np.zeros(SIZE, np.float32), np.array([0.0]), lum, lum,
                    no, cut)
        rows.append([float(o[0]) for o in outs])
    return np.array(rows)      # risk, ttc, miss, bearing_x, bearing_y


def test_a_looming_disk_is_a_risk_with_its_time_to_contact_and_bearing():
    out = _run("loom")
    risk, ttc, miss, bx, by = out[-1]
    assert risk > 0.5
    true_tau = 1.0 / (FPS * math.log(1.06))              # 0.57 s
    assert abs(ttc - true_tau) < 0.3 * true_tau
    assert miss < 0.3                                   # it holds its bearing
    assert abs(bx - 32.5 / 64) < 0.05 and abs(by - 24.5 / 48) < 0.05


def test_a_sliding_disk_is_no_risk():
    out = _run("slide")
    assert out[:, 0].max() == 0.0
    assert out[-1, 3] == -1.0                            # no bearing without a risk


def test_a_cut_ends_the_tracks():
    out = _run("loom", frames=24, cut_at=20)
    assert out[19, 0] > 0.3
    assert out[20, 0] == 0.0 and out[21, 0] == 0.0       # a new track must grow old again


def test_repeated_frames_lengthen_the_span_the_next_new_frame_measures_over():
    step = Stepper(ObjectTracks, size=SIZE, fps=FPS)
    assert float(step.state["memory"]["span"]) == 1.0 and float(step.state["memory"]["seen"]) == 0.0
    lum, _ = _frame(32.0, 24.0, 5.0)
    zero = np.zeros(SIZE, np.float32)
    args = (zero, zero, np.ones(SIZE, np.float32), zero, np.array([0.0]), lum, lum)
    for repeat in (False, True, True):
        step(*args, np.array([repeat]), np.array([False]))
    assert float(step.state["memory"]["span"]) == 3.0       # two repeats since the new frame
    assert float(step.state["memory"]["seen"]) == 1.0
    step(*args, np.array([False]), np.array([False]))
    assert float(step.state["memory"]["span"]) == 1.0
