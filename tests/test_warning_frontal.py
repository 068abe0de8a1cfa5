"""graphs/warning_frontal.yaml, the frontal-patch warning (not the thesis), on clips of the
synthetic drive set rendered afresh.  The set's figures (docs/warning.md) are measured by
``loomgraph evaluate warning_frontal --clips DIR --split test``."""

import pytest

import loomgraph

from .conftest import GRAPHS
from .test_warning_features import _clip, assert_points_at_the_car


@pytest.fixture(scope="module")
def graph():
    return loomgraph.load(GRAPHS / "warning_frontal.yaml")


def _warning(graph, name, fps=None):
    """The lead (s) of the first alarm on the clip, after checking that it points at the
    colliding car's box (within 5 % of the frame)."""
    frames, fps, contact, truth = _clip(name, fps)
    r = graph.run(frames, fps=fps)
    assert r.alarm_frame is not None, f"no warning; risk peaked at {r.outputs['risk'].max():.2f}"
    assert_points_at_the_car(r, truth)
    return (contact - r.alarm_frame) / fps


@pytest.mark.parametrize("fps", [15, 30, 60])
def test_the_braking_car_ahead_is_warned_of_half_a_second_ahead_at_15_30_and_60_fps(graph, fps):
    # near the focus of expansion the car barely moves against the camera's fitted motion
    # (the feature-track variant misses it at 15 fps), but it expands uniformly
    assert 0.5 <= _warning(graph, "approach_day_t1", fps) <= 2.0


@pytest.mark.parametrize("fps", [15, 30, 60])
def test_the_cut_in_is_warned_of_half_a_second_ahead_at_15_30_and_60_fps(graph, fps):
    assert 0.5 <= _warning(graph, "cut_in_day_t1", fps) <= 2.0


def test_a_car_passing_in_the_next_lane_raises_no_warning(graph):
    frames, fps, contact, _ = _clip("pass_day_t1")
    assert contact is None
    r = graph.run(frames, fps=fps)
    assert r.alarm_frame is None, f"warned at frame {r.alarm_frame}"


def test_the_cut_in_played_backwards_stays_quiet(graph):
    frames, fps, contact, _ = _clip("cut_in_day_t1")
    r = graph.run(frames[:contact + 1][::-1], fps=fps)
    assert r.alarm_frame is None, f"warned at frame {r.alarm_frame}"
