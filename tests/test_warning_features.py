"""graphs/warning_features.yaml, the sparse feature-track warning (not the thesis), on clips
of the synthetic drive set rendered afresh.  The set's figures (docs/warning.md) are
measured by ``loomgraph evaluate warning_features --clips DIR --split test``."""

import numpy as np
import pytest

import loomgraph
from loomgraph.stimuli import generate
from loomgraph.stimuli.drive import DriveParams, contact_frame, object_track
from loomgraph.stimuli.drive_set import planned

from .conftest import GRAPHS

SIZE = (96, 128)          # the drive set's size; the graph works at 240 × 432


@pytest.fixture(scope="module")
def graph():
    return loomgraph.load(GRAPHS / "warning_features.yaml")


def _clip(name, fps=None):
    """A drive-set clip rendered afresh (at its own frame rate, or at ``fps``): its frames,
    frame rate, contact frame and the object's ground truth."""
    clip = {c.name: c for c in planned("v2")}[name]
    fps = fps or clip.fps
    frames = np.round(generate("drive", clip.params, size=SIZE, fps=fps, seed=clip.seed))
    params = DriveParams(**clip.params)
    truth = object_track(params, size=SIZE, fps=fps, seed=clip.seed)
    return frames, fps, contact_frame(params, fps), truth


def assert_points_at_the_car(r, truth, margin=0.05):
    """The first alarm's bearing lies on the colliding car's box (within ``margin`` of the
    frame)."""
    box = truth[r.alarm_frame]
    bx, by = r.outputs["bearing_x"][r.alarm_frame], r.outputs["bearing_y"][r.alarm_frame]
    assert box["x0"] / SIZE[1] - margin <= bx <= box["x1"] / SIZE[1] + margin, (bx, box)
    assert box["y0"] / SIZE[0] - margin <= by <= box["y1"] / SIZE[0] + margin, (by, box)


def _lead(graph, frames, fps, contact):
    r = graph.run(frames, fps=fps)
    assert r.alarm_frame is not None, f"no warning; risk peaked at {r.outputs['risk'].max():.2f}"
    return (contact - r.alarm_frame) / fps


def test_a_car_cutting_in_is_warned_of_half_a_second_ahead_and_pointed_at(graph):
    # the graph's inlier distance (1.7 px) suits these upscaled frames; at the layer's
    # default of 1 px they give no warning at all
    frames, fps, contact, truth = _clip("cut_in_day_t1")
    r = graph.run(frames, fps=fps)
    assert r.alarm_frame is not None, f"no warning; risk peaked at {r.outputs['risk'].max():.2f}"
    lead = (contact - r.alarm_frame) / fps
    assert 0.5 <= lead <= 2.0, lead
    assert_points_at_the_car(r, truth)


def test_a_car_passing_in_the_next_lane_raises_no_warning(graph):
    frames, fps, contact, _ = _clip("pass_day_t1")
    assert contact is None
    r = graph.run(frames, fps=fps)
    assert r.alarm_frame is None, f"warned at frame {r.alarm_frame}"


def test_the_cross_validation_benchmark_replays_the_layer_as_the_graph_runs_it(graph):
    from loomgraph.benchmarks.warning_cv import feature_readout
    frames, fps, _, _ = _clip("cut_in_day_t1")
    r = graph.run(frames[40:80], fps=fps, probes=["luminance"])
    data = {"luminance": r.probes["luminance"], "scene_cut.cut": r.outputs["cut"], "fps": fps}
    replayed = feature_readout(data)
    assert r.outputs["risk"].max() > 0                       # the comparison is not vacuous
    np.testing.assert_array_equal(replayed[:, 0], r.outputs["risk"])
    np.testing.assert_array_equal(replayed[:, 3], r.outputs["bearing_x"])


@pytest.mark.parametrize("fps", [15, 30, 60])
def test_the_cut_in_is_warned_half_a_second_ahead_at_15_30_and_60_fps(graph, fps):
    frames, fps, contact, _ = _clip("cut_in_day_t1", fps)
    assert 0.5 <= _lead(graph, frames, fps, contact) <= 2.0


def test_the_cut_in_played_backwards_stays_quiet(graph):
    frames, fps, contact, _ = _clip("cut_in_day_t1")
    r = graph.run(frames[:contact + 1][::-1], fps=fps)
    assert r.alarm_frame is None, f"warned at frame {r.alarm_frame}"


@pytest.mark.xfail(strict=True, reason="measured: no warning at 15 fps (1.03 and 1.05 s ahead at "
                   "30 and 60 fps); the car's points move 0.01-0.07 frame widths/s against the "
                   "camera at 15 fps (medians 0.07-0.14 at 60 fps, where the tracking noise "
                   "adds to each frame's residual), under the 0.05 that makes a point a mover")
def test_the_braking_car_ahead_is_warned_at_15_fps(graph):
    frames, fps, contact, _ = _clip("approach_day_t1", 15)
    assert 0.5 <= _lead(graph, frames, fps, contact) <= 2.0
