import math

import cv2
import numpy as np

from loomgraph.layers.frontal_looms import FrontalLooms, _patch_motion

from ._stepper import Stepper
from .test_feature_looms import FPS, GROWTH, SIZE, _texture
from .test_feature_looms import _run as run_disk


def _run(growth, shift, frames=24, cut_at=None):
    """frontal_looms stepped on the textured disk of the feature_looms tests (a still
    background), scanning the whole frame: risk, ttc, miss, bearing_x, bearing_y per frame."""
    return run_disk(growth, shift, frames, cut_at, layer=FrontalLooms, top=0.0)


def test_a_looming_textured_disk_is_a_risk_with_its_time_to_contact_and_bearing():
    out, (cx, cy) = _run(GROWTH, 0.0)
    # a patch near the disk's centre holds its bearing; as the disk grows its texture
    # coarsens and fewer corners are left there, so the peak is mid-run
    assert np.all(out[11:19, 0] > 0.3)
    peak = int(np.argmax(out[:, 0]))
    risk, ttc, miss, bx, by = out[peak]
    true_tau = 1.0 / (FPS * math.log(1.0 + GROWTH))          # 1.13 s
    assert abs(ttc - true_tau) < 0.3 * true_tau
    assert miss < 0.5
    # it points at the disk (a patch on it, not necessarily its centre)
    radius = 22.0 * (1.0 + GROWTH) ** (peak + 1)
    assert math.hypot(bx * SIZE[1] - cx, by * SIZE[0] - cy) < radius


def test_a_disk_sliding_sideways_at_constant_size_is_no_risk():
    out, _ = _run(0.0, 1.5)
    assert out[:, 0].max() == 0.0
    assert np.all(out[:, 3] == -1.0)


def test_a_scene_cut_restarts_the_points():
    out, _ = _run(GROWTH, 0.0, frames=20, cut_at=14)
    assert out[14:, 0].max() == 0.0
    assert _run(GROWTH, 0.0, frames=20)[0][14:, 0].max() > 0.0


def test_uniform_expansion_is_frontal_and_the_roads_stretch_is_not():
    rng = np.random.default_rng(0)
    then = rng.uniform(-20, 20, (30, 2)).astype(np.float32)

    def motion(a):
        return _patch_motion(then, (then @ np.asarray(a).T).astype(np.float32) + 5.0, 1.0)

    grow, shear, inliers = motion([[1.1, 0.0], [0.0, 1.1]])
    assert abs(grow - math.log(1.1)) < 1e-3 and shear < 0.01 and inliers.all()
    # the road ahead: its image stretches twice as fast down the frame as across it
    grow, shear, _ = motion([[1.05, 0.0], [0.0, 1.1]])
    assert abs(grow - 0.5 * math.log(1.05 * 1.1)) < 1e-3
    assert 0.3 < shear < 0.4
    # a shear of the same size counts the same as a stretch
    assert abs(motion([[1.075, 0.025], [0.025, 1.075]])[1] - 0.025 / grow) < 0.02
    assert motion([[0.95, 0.0], [0.0, 0.95]]) is None        # shrinking: no approach


def test_a_surface_stretching_like_the_road_is_no_risk():
    # texture that stretches down the frame twice as fast as across it (the road ahead):
    # it expands, with a time to contact within the horizon, but deforms.  Ten points a
    # patch: with the default six, the deformation of these 19-px patches is measured to
    # about ±0.2 of the expansion, and a few of the dozens fitted pass (risk up to 0.35)
    step = Stepper(FrontalLooms, size=SIZE, fps=FPS, top=0.0, min_points=10)
    texture = _texture(0)
    ys, xs = np.mgrid[0:SIZE[0], 0:SIZE[1]].astype(np.float32)
    cx, cy = SIZE[1] / 2, SIZE[0] / 2
    stretched = []
    for t in range(24):
        sx, sy = 1.015 ** t, 1.03 ** t
        lum = cv2.remap(texture, (xs - cx) / sx + 128.0, (ys - cy) / sy + 128.0,
                        cv2.INTER_LINEAR)
        stretched.append(float(step(lum)[0][0]))
    assert max(stretched) < 0.1                # far below any threshold in use (0.2-0.5)
    # the same texture expanding uniformly at the mean of the two rates is a risk
    step = Stepper(FrontalLooms, size=SIZE, fps=FPS, top=0.0, min_points=10)
    uniform = []
    for t in range(24):
        s = (1.015 * 1.03) ** (0.5 * t)
        lum = cv2.remap(texture, (xs - cx) / s + 128.0, (ys - cy) / s + 128.0, cv2.INTER_LINEAR)
        uniform.append(float(step(lum)[0][0]))
    assert max(uniform) > 0.25


def test_the_offset_at_contact_is_a_distance_whichever_way_the_object_drifts():
    for shift in (-0.4, 0.4):
        out, _ = _run(GROWTH, shift)
        risky = out[out[:, 0] > 0]
        assert len(risky) and np.all(risky[:, 2] >= 0.0), (shift, risky[:, 2])
        assert risky[:, 2].max() > 0.05                     # the drift is seen
