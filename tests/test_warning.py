"""graphs/warning.yaml, the collision warning (not the thesis): behaviour on small synthetic
input.  The real-clip figures (docs/warning.md) are measured by
``python -m loomgraph.benchmarks.warning_cv``, cross-validated."""

import numpy as np
import pytest

import loomgraph
from loomgraph.stimuli import generate

from .conftest import GRAPHS

# the plain looming disk: black on white, diameter 2 -> 40 px over 2 s as an object coming
# at constant speed; the last frame is about 0.1 s before contact
PLAIN = {"start_size": 2, "end_size": 40, "approach_time": 2, "motion": "loomlike"}


@pytest.fixture(scope="module")
def warning():
    return loomgraph.load(GRAPHS / "warning.yaml")


def contact_time(fps):
    """Seconds from the clip's start to contact for PLAIN at ``fps``: the diameter grows as
    k / (t_c − t) from 2 to 40 px, so the last approach frame is T / 19 s before contact."""
    frames = round(2 * fps)
    return (5 + frames - 1) / fps + (frames - 1) / fps / 19


def lead(result, fps):
    assert result.alarm_frame is not None, f"no alarm; risk peaked at {result.outputs['risk'].max():.2f}"
    return contact_time(fps) - result.alarm_frame / fps


def test_a_looming_disk_warns_at_least_0_3_s_before_contact(warning):
    r = warning.run(generate("looming", PLAIN), fps=30)
    assert 0.3 <= lead(r, 30) <= 2.0
    assert 0 < r.outputs["ttc"][r.alarm_frame] < 3.0


def test_the_same_verdict_at_15_and_30_fps(warning):
    leads = [lead(warning.run(generate("looming", PLAIN, fps=fps), fps=fps), fps)
             for fps in (15, 30)]
    assert all(0.3 <= x <= 2.0 for x in leads), leads


def test_the_bearing_points_at_the_disk(warning):
    r = warning.run(generate("looming", {**PLAIN, "center_x": 40, "center_y": 30}), fps=30)
    assert r.alarm_frame is not None
    bx, by = r.outputs["bearing_x"], r.outputs["bearing_y"]
    on = np.flatnonzero(r.outputs["alarm"])
    assert np.all(np.abs(bx[on] - 40.5 / 128) < 0.06), bx[on]
    assert np.all(np.abs(by[on] - 30.5 / 96) < 0.06), by[on]


@pytest.mark.parametrize("name, params", [
    ("receding", {}), ("receding", {"background_lum": 64}),
    ("translating", {"speed": 30}), ("translating", {"speed": 100}),
])
def test_quiet_on_receding_and_translating(warning, name, params):
    r = warning.run(generate(name, params), fps=30)
    assert r.alarm_frame is None, f"alarm at frame {r.alarm_frame}"


def test_a_loom_played_backwards_stays_quiet(warning):
    r = warning.run(generate("looming", PLAIN)[::-1].copy(), fps=30)
    assert r.alarm_frame is None, f"alarm at frame {r.alarm_frame}"


def test_a_scene_cut_is_detected_and_raises_no_alarm(warning):
    first = generate("panning", {"texture": "brick"})[:30]
    second = generate("drive", {"object": "none", "duration": 1.0}, seed=1)
    r = warning.run(np.concatenate([first, second]), fps=30)
    assert np.flatnonzero(r.outputs["cut"]).tolist() == [30]
    assert r.alarm_frame is None, f"alarm at frame {r.alarm_frame}"
    assert r.outputs["risk"][30] == 0.0


@pytest.mark.parametrize("clip", ["nc03", "nc07"])
def test_quiet_on_the_real_clips_without_a_collision(crash_dir, warning, clip):
    """nc03's roadside foliage and parallax and nc07's traffic set the false-alarm bound of
    a warning; the graph must stay quiet on both (the CV figures: docs/warning.md)."""
    from loomgraph.thesis.crash import Outcome, load_clips
    from loomgraph.io.media import open_source
    (found,) = [c for c in load_clips(crash_dir) if c.name == clip]
    r = warning.run(open_source(found.path))
    assert Outcome(found, r.frames, r.alarm_frame).verdict == "TN", f"alarm at {r.alarm_frame}"


def test_the_cross_validation_benchmark_replays_the_tracks_as_the_graph_runs_them(warning):
    from loomgraph.benchmarks.warning_cv import FRONT, readout
    r = warning.run(generate("looming", PLAIN), fps=30, probes=FRONT)
    data = {**r.probes, "fps": 30.0}
    replayed = readout(data, min_speed=0.15)
    assert r.outputs["risk"].max() > 0                       # the comparison is not vacuous
    np.testing.assert_array_equal(replayed[:, 0], r.outputs["risk"])
    np.testing.assert_array_equal(replayed[:, 3], r.outputs["bearing_x"])
