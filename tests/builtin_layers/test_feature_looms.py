import math

import cv2
import numpy as np

from loomgraph.layers.feature_looms import FeatureLooms

from ._stepper import Stepper

SIZE = (120, 160)
FPS = 30.0
GROWTH = 0.03                       # the disk's radius grows 3 % a frame


def _texture(seed, n=256):
    rng = np.random.default_rng(seed)
    return cv2.GaussianBlur(rng.uniform(0, 255, (n, n)).astype(np.float32), (0, 0), 2.0)


def _frame(background, disk, cx, cy, r):
    """A textured disk of radius ``r`` (its texture scaled with it) on a still textured
    background."""
    ys, xs = np.mgrid[0:SIZE[0], 0:SIZE[1]].astype(np.float32)
    inside = (xs - cx) ** 2 + (ys - cy) ** 2 <= r ** 2
    mx = (xs - cx) / r * 60.0 + 128.0
    my = (ys - cy) / r * 60.0 + 128.0
    spots = cv2.remap(disk, mx, my, cv2.INTER_LINEAR)
    return np.where(inside, spots, background[:SIZE[0], :SIZE[1]])


def _run(growth, shift, frames=24, cut_at=None, layer=FeatureLooms, **params):
    """Steps ``layer`` (feature_looms) on the disk; returns risk, ttc, miss, bearing_x,
    bearing_y per frame."""
    step = Stepper(layer, size=SIZE, fps=FPS, **params)
    background, disk = _texture(0), _texture(1)
    cx, cy, r = 80.0, 60.0, 22.0
    rows = []
    for t in range(frames):
        r *= 1.0 + growth
        cx += shift
        lum = _frame(background, disk, cx, cy, r)
        outs = step(lum, np.array([t == cut_at]))
        rows.append([float(o[0]) for o in outs])
    return np.array(rows), (cx, cy)


def test_a_looming_textured_disk_is_a_risk_with_its_time_to_contact_and_bearing():
    out, (cx, cy) = _run(GROWTH, 0.0)
    risk, ttc, miss, bx, by = out[-1]
    assert risk > 0.3
    true_tau = 1.0 / (FPS * math.log(1.0 + GROWTH))          # 1.13 s
    assert abs(ttc - true_tau) < 0.3 * true_tau
    assert miss < 0.5                                         # it holds its bearing
    assert abs(bx - cx / SIZE[1]) < 0.1 and abs(by - cy / SIZE[0]) < 0.1


def test_a_disk_sliding_sideways_at_constant_size_is_no_risk():
    out, _ = _run(0.0, 1.5)
    assert out[:, 0].max() == 0.0
    assert np.all(out[:, 3] == -1.0)


def test_a_scene_cut_restarts_the_points():
    out, _ = _run(GROWTH, 0.0, frames=20, cut_at=14)
    # the points seen before the cut are gone: no object is old enough for a window
    assert out[14:, 0].max() == 0.0
    assert _run(GROWTH, 0.0, frames=20)[0][14:, 0].max() > 0.0



def test_a_repeated_frame_in_place_of_a_lost_one_keeps_the_time_to_contact():
    # a capture pipeline that repeats the last frame when one is late: the scene moves on, so
    # the motion after the repeat spans two frame intervals
    background, disk = _texture(0), _texture(1)
    scene = [_frame(background, disk, 80.0, 60.0, 22.0 * (1.0 + GROWTH) ** (t + 1))
             for t in range(24)]
    captured = [scene[t - 1] if t % 4 == 3 else scene[t] for t in range(24)]
    results = []
    for frames in (scene, captured):
        step = Stepper(FeatureLooms, size=SIZE, fps=FPS)
        for lum in frames:
            out = [float(o[0]) for o in step(lum, np.array([False]))]
        results.append(out)
    (risk, ttc, *_), (risk_r, ttc_r, *_) = results
    assert risk > 0.3 and risk_r > 0.3
    assert abs(ttc_r - ttc) < 0.1 * ttc, (ttc, ttc_r)


def test_a_loom_drifting_left_misses_by_a_positive_offset():
    out, _ = _run(GROWTH, -0.4)
    risky = out[out[:, 0] > 0]
    assert len(risky) > 0
    assert np.all(risky[:, 2] > 0), risky[:, 2]              # |ẋ| τ / width, a distance


def test_a_repeated_frame_in_place_of_a_lost_one_keeps_the_points_speeds():
    # the speed after the repeat is the distance moved over the two intervals it spans
    background, disk = _texture(0), _texture(1)
    scene = [_frame(background, disk, 80.0 + 0.8 * t, 60.0, 22.0) for t in range(16)]
    captured = [scene[t - 1] if t == 12 else scene[t] for t in range(16)]
    speeds = []
    for frames in (scene, captured):
        step = Stepper(FeatureLooms, size=SIZE, fps=FPS)
        for lum in frames[:14]:
            step(lum, np.array([False]))
        info = step.state["info"]
        speed = info[info[:, 0] > 0, 3]                   # px/s, smoothed over 0.1 s
        speeds.append(np.median(speed[speed > 10.0]))     # the disk's (24 px/s); not the still
    assert abs(speeds[1] - speeds[0]) < 0.15 * speeds[0], speeds     # background's noise


def test_motion_linked_groups_split_neighbours_that_moved_differently():
    from loomgraph.layers.feature_looms import _motion_groups
    # two rows of points side by side, 4 px apart: one moved 10 px right, the other still
    xy = np.array([[x, y] for y in (0.0, 4.0) for x in np.arange(0.0, 40.0, 4.0)])
    moved = np.where(xy[:, 1:] == 0.0, [[10.0, 0.0]], [[0.0, 0.0]])
    labels = _motion_groups(xy, moved, radius=5.0, max_diff=3.0)
    assert len(set(labels[xy[:, 1] == 0])) == 1 and len(set(labels[xy[:, 1] == 4])) == 1
    assert labels[0] != labels[-1]
    # moved alike, they are one group; beyond the radius, each point is its own
    assert len(set(_motion_groups(xy, np.zeros_like(xy), radius=5.0, max_diff=3.0))) == 1
    assert len(set(_motion_groups(xy, np.zeros_like(xy), radius=3.0, max_diff=3.0))) == len(xy)


def test_motion_linked_groups_still_find_a_looming_disk():
    step = Stepper(FeatureLooms, size=SIZE, fps=FPS, link=0.1)
    background, disk = _texture(0), _texture(1)
    r = 22.0
    for t in range(24):
        r *= 1.0 + GROWTH
        out = [float(o[0]) for o in step(_frame(background, disk, 80.0, 60.0, r),
                                          np.array([False]))]
    true_tau = 1.0 / (FPS * math.log(1.0 + GROWTH))
    assert out[0] > 0.3 and abs(out[1] - true_tau) < 0.3 * true_tau, out


def test_a_streak_restarts_or_decays_outside_a_risky_group():
    from loomgraph.layers._corner_tracks import next_streak
    streak, risky = np.array([0.0, 3.0, 3.0, 1.0]), np.array([True, True, False, False])
    assert next_streak(streak, risky, 1.0, decay=False).tolist() == [1.0, 4.0, 0.0, 0.0]
    assert next_streak(streak, risky, 1.0, decay=True).tolist() == [1.0, 4.0, 2.0, 0.0]
    # after a repeated frame the step spans two intervals either way
    assert next_streak(streak, risky, 2.0, decay=True).tolist() == [2.0, 5.0, 1.0, 0.0]
