"""Robustness of a collision graph's verdict on the project's stimuli, and the
``loomgraph robustness`` harness.

Every check runs each graph of GRAPHS on a synthetic clip as it is and transformed
(:mod:`loomgraph.stimuli.transforms`) and compares the verdicts, scored by the harness
(:func:`loomgraph.thesis.robustness.check`: the first alarm mapped back to the clip's own time
line, the timely rule).  A disk loom counts its last frame as the contact frame, and its disk
stands still for DISK_LEAD_S first, so an alarm long before it moves is premature.  Where a
graph fails a check today, the case is a strict xfail that names what was measured, so it
flips to a failure (to be unmarked) when a model fixes it.
"""

import functools
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import loomgraph
from loomgraph.model.errors import ParameterError
from loomgraph.engine.result import Result
from loomgraph.thesis.crash import Clip
from loomgraph.thesis.robustness import check, check_graphs, parse_settings, parse_transforms
from loomgraph.stimuli import generate
from loomgraph.stimuli.drive import DriveParams, contact_frame

from .conftest import GRAPHS as GRAPH_DIR

#: the graphs every check runs on: the real-video detector and the three collision warnings
GRAPHS = ["collision", "warning", "warning_features", "warning_frontal"]
#: the dim-light and noise checks also run collision.yaml behind the thesis' dark adaptation
LIGHT_GRAPHS = GRAPHS + ["collision_dark_adapted"]

#: the synthetic clips: stimulus, parameters, collision
CASES = {
    "loom": ("looming", {}, True),
    "loom_off_centre": ("looming", {"center_x": 30, "center_y": 30}, True),
    "recede": ("receding", {}, False),
    "approach": ("drive", {"duration": 3.4, "object": "approach", "closing_speed": 10,
                           "contact": 3.0, "supersample": 1}, True),
    "road": ("drive", {"duration": 2.5, "supersample": 1}, False),
    "big_disk_recedes": ("receding", {"start_size": 200, "end_size": 30}, False),
    "truck_pulls_away": ("drive", {"duration": 2.5, "object": "recede", "start_distance": 1.5,
                                   "object_width": 2.5, "closing_speed": 4,
                                   "supersample": 1}, False),
    "blank": ("blank", {}, False),
}

#: seconds of still frames before a disk moves: more than the timely window's 2 s before its
#: contact (the last frame, 1 s of motion later), so an alarm in the first 1.2 s is premature
DISK_LEAD_S = 2.2

#: the sparse warnings' two blind spots, measured on every check that uses them
FEATURES_DISK = ("measured: warning_features never alarms on a plain disk on a white ground, "
                 "as it is or transformed: a median of 5 corners are tracked on it (at most "
                 "32), and its risk stays 0")
FEATURES_APPROACH = ("measured: warning_features never alarms on the synthetic approach (a "
                     "braking car on the road), as it is or transformed: 257 corners are "
                     "tracked (median), and its risk stays 0")
FRONTAL_DISK = ("measured: warning_frontal never alarms on a plain disk on a white ground, as "
                "it is or transformed: at most 10 corners (median 0) live for its 0.25 s "
                "window, and no patch is fitted")
FRONTAL_APPROACH = ("measured: warning_frontal never alarms on the synthetic approach (a "
                    "braking car on the road, rendered without supersampling), as it is or "
                    "transformed: a median of 44 corners live for its 0.25 s window, a median "
                    "of 2 patches are fitted a frame, and they deform as the road does; the "
                    "scene cut also fires on 4 of the last 10 frames")
#: the checks on the disk loom and on the approach that the sparse warnings fail
DISK_CHECKS = [("base", "loom"), ("base", "loom_off_centre"), ("fps", "loom"),
               ("rate", "loom-half_rate"), ("rate", "loom-double_rate"),
               ("mirror", "loom_off_centre"), ("dim", "loom"), ("noise", "loom"),
               ("frame", "loom_off_centre-crop"), ("frame", "loom_off_centre-zoom"),
               ("frames", "loom-repeat_frames"), ("frames", "loom-drop_frames")]
APPROACH_CHECKS = [("base", "approach"), ("fps", "approach"), ("rate", "approach-half_rate"),
                   ("mirror", "approach"), ("dim", "approach"), ("noise", "approach"),
                   ("frame", "approach-crop"), ("frame", "approach-zoom"),
                   ("frames", "approach-repeat_frames"), ("frames", "approach-drop_frames")]

#: (graph, test, case) -> what was measured where the graph fails the check today
XFAIL = {
    **{("warning_features", *check): FEATURES_DISK for check in DISK_CHECKS},
    **{("warning_features", *check): FEATURES_APPROACH for check in APPROACH_CHECKS},
    **{("warning_frontal", *check): FRONTAL_DISK for check in DISK_CHECKS},
    **{("warning_frontal", *check): FRONTAL_APPROACH for check in APPROACH_CHECKS},
    ("warning", "base", "approach"):
        "measured: no alarm on the synthetic approach (a braking car on the road): FN",
    ("warning", "fps", "approach"):
        "measured: the warning graph never alarms on the synthetic approach (a braking car on the road), as it is or transformed: its tracks do not form on the car",
    ("warning", "rate", "approach-half_rate"):
        "measured: the warning graph never alarms on the synthetic approach (a braking car on the road), as it is or transformed: its tracks do not form on the car",
    ("warning", "rate", "approach-double_rate"):
        "measured: the warning graph never alarms on the synthetic approach (a braking car on the road), as it is or transformed: its tracks do not form on the car",
    ("warning", "mirror", "approach"):
        "measured: the warning graph never alarms on the synthetic approach (a braking car on the road), as it is or transformed: its tracks do not form on the car",
    ("warning", "dim", "approach"):
        "measured: the warning graph never alarms on the synthetic approach (a braking car on the road), as it is or transformed: its tracks do not form on the car",
    ("warning", "noise", "approach"):
        "measured: the warning graph never alarms on the synthetic approach (a braking car on the road), as it is or transformed: its tracks do not form on the car",
    ("warning", "frame", "approach-crop"):
        "measured: the warning graph never alarms on the synthetic approach (a braking car on the road), as it is or transformed: its tracks do not form on the car",
    ("warning", "frame", "approach-zoom"):
        "measured: the warning graph never alarms on the synthetic approach (a braking car on the road), as it is or transformed: its tracks do not form on the car",
    ("warning", "frames", "approach-repeat_frames"):
        "measured: the warning graph never alarms on the synthetic approach (a braking car on the road), as it is or transformed: its tracks do not form on the car",
    ("warning", "frames", "approach-drop_frames"):
        "measured: the warning graph never alarms on the synthetic approach (a braking car on the road), as it is or transformed: its tracks do not form on the car",
    ("warning", "dim", "loom"):
        "measured: no alarm on the dimmed, noisy loom (TP as it is, first alarm at frame 77)",
    ("warning", "noise", "loom"):
        "measured: no alarm on the loom with sensor noise (TP as it is, first alarm at frame 77)",
    ("warning", "cut", "texture_to_loom"):
        "measured: after the cut the loom alarms 18 frames later than without it (frame 95 against 77 on the loom's own time line): the tracks restart from nothing",
    ("warning", "cut", "loom_to_recede"):
        "measured: an alarm on the cut's frame (frame 30), though the cut is flagged",
    ("collision", "fps", "loom"): "measured: no alarm at 15 fps (NMP peak 0.97, a single "
                                  "spike); alarms at 30 and 60 fps",
    ("collision", "rate", "loom-half_rate"): "measured: no alarm (NMP peak 0.91, one "
                                               "spike)",
    ("collision", "frame", "big_disk_recedes-crop"): "measured: alarm at frame 77 of 96 once "
                                                     "the disk is cropped to fill the frame",
    ("collision", "fills", "big_disk_recedes-60"): "measured: alarm at frame 146 of 192 at "
                                                   "60 fps (quiet at 30 fps)",
    ("collision", "fills", "truck_pulls_away-30"): "measured: alarm at frame 17 of 75 (at "
        "frame 10 before the 0.5 s warm-up)",
    ("collision", "fills", "truck_pulls_away-60"): "measured: alarm at frame 34 of 150 (at "
        "frame 17 before the 0.5 s warm-up)",
    ("collision", "cut", "disk_to_road"): "measured: alarm 2 frames after the cut: the "
        "slow ego-motion expansion is kept across a cut (from the shot before, where the "
        "camera stood), so the road's forward expansion stays in the residual at first",
    ("collision", "frames", "road-drop_frames"): "measured: alarm at frame 37 of 68 (frame 41 "
        "of the drive); the approach with dropped frames alarms at the same frame, 1.6 s "
        "before its contact, which the timely rule counts as a detection",
    ("collision_dark_adapted", "noise", "loom"): "measured: no alarm on the noisy loom behind "
        "the dark adaptation (NMP peak 0.79 on the last frame, one spike); collision.yaml "
        "alone alarms on it",
}


@functools.lru_cache(maxsize=None)
def graph(name):
    return loomgraph.load(GRAPH_DIR / f"{name}.yaml")


@functools.lru_cache(maxsize=None)
def clip(case, fps=30):
    """The case's frames at ``fps`` and its labels as a crash-folder Clip."""
    stimulus, params, collision = CASES[case]
    if stimulus == "blank":                          # a plain mid-grey wall, 40 frames
        frames = np.full((round(40 * fps / 30), 96, 128), 128.0, np.float32)
    else:
        if stimulus in ("looming", "receding"):   # a still lead, so an early alarm is premature
            params = {**params, "leading_frames": round(DISK_LEAD_S * fps)}
        frames = generate(stimulus, params, fps=fps, seed=3)
    contact = None
    if collision:
        contact = (contact_frame(DriveParams(**params), fps) if stimulus == "drive"
                   else len(frames) - 1)
    return frames, Clip(case, Path(case), collision, "day", "", contact)


def verdict(graph_name, case, transform="none", fps=30, **kwargs):
    frames, labels = clip(case, fps)
    expected = "TP" if labels.collision and transform != "reverse" else "TN"
    return check(graph(graph_name), labels, frames, fps, transform, expected=expected, **kwargs)


def grid(test, cases, transforms=(None,), graphs=GRAPHS):
    """pytest params (graph, case[, transform]) with the known failures as strict xfails."""
    params = []
    for g in graphs:
        for case in cases:
            for t in transforms:
                key = (g, test, case if t is None else f"{case}-{t}")
                marks = [pytest.mark.xfail(strict=True, reason=XFAIL[key])] if key in XFAIL \
                    else []
                values = (g, case) if t is None else (g, case, t)
                params.append(pytest.param(*values, id="-".join(v for v in values),
                                           marks=marks))
    return params


def described(c):
    return (f"{c.clip} under {c.transform}: {c.verdict}, expected {c.expected} "
            f"(first alarm at frame {c.alarm_frame} of {c.frames}, on the clip's own time line "
            f"{c.alarm_at})")


@pytest.mark.parametrize("graph_name, case",
                         grid("base", ["loom", "loom_off_centre", "recede", "approach", "road",
                                       "big_disk_recedes", "blank"]))
def test_the_cases_are_scored_right_as_they_are(graph_name, case):
    """The invariance checks below start from a correct verdict on each clip they use."""
    c = verdict(graph_name, case)
    assert c.kept, described(c)


# --------------------------------------------------------------------------- frame rate

@pytest.mark.parametrize("graph_name, case",
                         grid("fps", ["loom", "recede", "approach", "road"]))
def test_same_verdict_at_15_30_and_60_fps(graph_name, case):
    """The clip rendered at 15, 30 and 60 frames/s: time constants, flow and expansion are
    per second, so the verdict must not change."""
    checks = {fps: verdict(graph_name, case, fps=fps) for fps in (15, 30, 60)}
    assert all(c.kept for c in checks.values()), \
        "; ".join(f"{fps} fps: {described(c)}" for fps, c in checks.items())


@pytest.mark.parametrize("graph_name, case, transform",
                         grid("rate", ["loom", "recede", "approach", "road"],
                              ["half_rate", "double_rate"]))
def test_half_and_double_rate_keep_the_verdict(graph_name, case, transform):
    c = verdict(graph_name, case, transform)
    assert c.kept, described(c)


# --------------------------------------------------------------------------- image

@pytest.mark.parametrize("graph_name, case",
                         grid("mirror", ["loom_off_centre", "recede", "approach", "road"]))
def test_mirror_keeps_the_verdict(graph_name, case):
    c = verdict(graph_name, case, "mirror")
    assert c.kept, described(c)


@pytest.mark.parametrize("graph_name, case",
                         grid("dim", ["loom", "recede", "approach", "road"],
                              graphs=LIGHT_GRAPHS))
def test_dim_night_keeps_the_verdict(graph_name, case):
    """Gamma-darkened to peak 40 with shot and read noise (the dim transform's defaults)."""
    c = verdict(graph_name, case, "dim")
    assert c.kept, described(c)


@pytest.mark.parametrize("graph_name, case",
                         grid("noise", ["loom", "recede", "approach", "road", "blank"],
                              graphs=LIGHT_GRAPHS))
def test_sensor_noise_keeps_the_verdict(graph_name, case):
    c = verdict(graph_name, case, "noise")
    assert c.kept, described(c)


@pytest.mark.parametrize("graph_name, case, transform",
                         grid("frame", ["loom_off_centre", "recede", "approach", "road",
                                        "big_disk_recedes"], ["crop", "zoom"]))
def test_crop_and_zoom_keep_the_verdict(graph_name, case, transform):
    c = verdict(graph_name, case, transform)
    assert c.kept, described(c)


# --------------------------------------------------------------------------- time line

@pytest.mark.parametrize("graph_name, case",
                         grid("reverse", ["loom", "loom_off_centre", "approach"]))
def test_reversed_playback_stays_quiet(graph_name, case):
    """An approach played backwards is a retreat: any alarm is a false alarm."""
    c = verdict(graph_name, case, "reverse")
    assert c.verdict == "TN", described(c)


@pytest.mark.parametrize("graph_name, case, fps",
                         [p for p in grid("fills", ["big_disk_recedes", "truck_pulls_away"],
                                          ["30", "60"])])
def test_a_large_object_that_fills_the_frame_and_recedes_stays_quiet(graph_name, case, fps):
    c = verdict(graph_name, case, fps=int(fps))
    assert c.verdict == "TN", described(c)


#: scene cuts: the clip whose first second comes before the cut, and the clip after it
CUTS = {"texture_to_loom": ("panning", "loom"), "disk_to_loom": ("translating", "loom"),
        "road_to_approach": ("road", "approach"), "disk_to_road": ("translating", "road"),
        "loom_to_recede": ("looming", "recede")}


def _before(name):
    """A case's frames, or a stimulus with its defaults (its first second is spliced in)."""
    return clip(name)[0] if name in CASES else generate(name, {"speed": 30}
                                                          if name == "translating" else {})


@pytest.mark.parametrize("graph_name, pair", grid("cut", list(CUTS)))
def test_a_scene_cut_raises_no_alarm_and_resets_the_state(graph_name, pair):
    """Another clip's first second spliced in front: no alarm in the half second after the
    cut, and the clip after it is judged as on its own (its first alarm, if it has one,
    within two frames of where it comes without the cut)."""
    before, after = CUTS[pair]
    alone = verdict(graph_name, after)
    c = verdict(graph_name, after, "scene_cut", before=_before(before))
    assert not c.cut_alarm, f"alarm at the cut: {described(c)}"
    assert c.verdict == alone.verdict, described(c)
    if alone.alarm_at is not None:
        assert abs(c.alarm_at - alone.alarm_at) <= 2, (c.alarm_at, alone.alarm_at)


@pytest.mark.parametrize("graph_name, case, transform",
                         grid("frames", ["loom", "recede", "approach", "road"],
                              ["repeat_frames", "drop_frames"]))
def test_repeated_and_dropped_frames_keep_the_verdict(graph_name, case, transform):
    """One frame in ten shown twice, or lost (the transforms' default rate)."""
    c = verdict(graph_name, case, transform)
    assert c.kept, described(c)


# --------------------------------------------------------------------------- the harness

class AlarmAt:
    """A stand-in graph that alarms from frame ``at`` of whatever it is given."""

    fps = 30.0

    def __init__(self, at):
        self.at = at

    def run(self, frames, fps=None):
        alarm = np.zeros(len(frames), bool)
        if self.at is not None and self.at < len(frames):
            alarm[self.at:] = True
        return Result("stub", fps, len(frames), {"alarm": alarm}, roles={"alarm": "alarm"})


def test_an_alarm_is_scored_on_the_clips_own_time_line():
    frames = np.zeros((100, 4, 4), np.float32)
    labels = Clip("c", Path("c"), True, "day", "", 90)
    # at 15 fps frame 10 shows frame 20: 70 frames (2.3 s) before contact, premature
    assert check(AlarmAt(10), labels, frames, 30, "half_rate", expected="TP").verdict \
        == "premature"
    # at 60 fps frame 130 shows frame 65: in the timely window
    c = check(AlarmAt(130), labels, frames, 30, "double_rate", expected="TP",
              options={"method": "blend"})
    assert (c.alarm_frame, c.alarm_at, c.verdict, c.kept) == (130, 65, "TP", True)
    # backwards, any alarm is a false alarm; no alarm is the right answer
    assert check(AlarmAt(95), labels, frames, 30, "reverse", expected="TN").verdict == "FP"
    assert check(AlarmAt(None), labels, frames, 30, "reverse", expected="TN").kept
    # an alarm before a cut is not the clip's; one just after it is an alarm at the cut
    before = np.zeros((30, 4, 4), np.float32)
    c = check(AlarmAt(5), labels, frames, 30, "scene_cut", expected="TP", before=before)
    assert (c.alarm_frame, c.alarm_at, c.cut_alarm, c.verdict) == (30, 0, True, "premature")
    c = check(AlarmAt(110), labels, frames, 30, "scene_cut", expected="TP", before=before)
    assert (c.alarm_at, c.cut_alarm, c.verdict) == (80, False, "TP")


def test_check_graphs_counts_the_verdicts_kept(tmp_path):
    for name in ("a", "b"):
        np.save(tmp_path / f"{name}.npy", np.zeros((100, 4, 4), np.float32))
    clips = [Clip("a", tmp_path / "a.npy", True, "day", "", 90),
             Clip("b", tmp_path / "b.npy", False, "day", "", None)]
    [r] = check_graphs({"stub": AlarmAt(80)}, clips, ["half_rate", "reverse", "scene_cut"])
    verdicts = {(c.clip, c.transform): c.verdict for c in r.checks}
    assert verdicts[("a", "none")] == "TP" and verdicts[("b", "none")] == "FP"
    # half rate: frame 80 shows frame 160, past the clip: no alarm
    assert verdicts[("a", "half_rate")] == "FN" and r.kept("half_rate") == (0, 2)
    assert r.kept("reverse") == (0, 2) and r.alarms("reverse") == 2
    assert r.detections("reverse") == {"tp": 0, "positives": 0, "fp": 2, "negatives": 2}
    assert r.detections("none") == {"tp": 1, "positives": 1, "fp": 1, "negatives": 1}
    assert verdicts[("a", "scene_cut")] == "TP" and r.kept("scene_cut") == (2, 2)


def test_transform_names_and_settings_are_checked():
    assert parse_transforms(None)[0] == "half_rate" and parse_transforms("mirror, dim") == \
        ["mirror", "dim"]
    assert parse_settings(["dim.peak=20", "noise.photons=none", "half_rate.offset=1"]) == \
        {"dim": {"peak": 20.0}, "noise": {"photons": None}, "half_rate": {"offset": 1}}
    for bad, words in [("mirorr", "did you mean 'mirror'"), (",", "separated by commas")]:
        with pytest.raises(ParameterError, match=words):
            parse_transforms(bad)
    for bad, words in [(["dim.pek=2"], "no setting 'pek'"), (["dim.peak=dark"], "not a float"),
                       (["dim=2"], "TRANSFORM.SETTING=VALUE"), (["mirror.x=1"], "no setting"),
                       (["crop.fraction=nan"], "not a float"), (["dim.peak=none"], "not a")]:
        with pytest.raises(ParameterError, match=words):
            parse_settings(bad)


def cli(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "loomgraph.cli", *args], capture_output=True,
                          text=True, timeout=timeout)


def test_robustness_command_end_to_end(tmp_path):
    folder = tmp_path / "clips"
    folder.mkdir()
    np.save(folder / "loom.npy", generate("looming", {}))
    np.save(folder / "away.npy", generate("receding", {}))
    (folder / "labels.csv").write_text("clip,collision,light,contact_frame,notes\n"
                                       "loom,1,day,34,looming disk\naway,0,day,,receding\n")
    out = tmp_path / "out"
    proc = cli("robustness", "collision", "--clips", str(folder), "--transforms",
               "mirror,reverse", "--setting", "reverse.x=1")
    assert proc.returncode == 2 and "reverse has no setting 'x'" in proc.stderr
    proc = cli("-q", "robustness", "collision", "--clips", str(folder), "--transforms",
               "mirror,reverse", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    assert "| as it is | – | TP 1/1, FP 0/1 |" in proc.stdout
    assert "| mirror | – | 2/2 (1.00) · TP 1/1, FP 0/1 |" in proc.stdout
    # the receding disk, reversed, looms
    assert "| reverse | – | 1/2 (0.50) · FP 1/2 |" in proc.stdout
    assert "| away | TN | TN | **FP** |" in proc.stdout
    data = json.loads((out / "robustness.json").read_text())
    assert data["graphs"]["collision"]["kept"]["reverse"] == {
        "kept": 1, "clips": 2, "alarms": 1, "tp": 0, "positives": 0, "fp": 1, "negatives": 2}
    loom = [c for c in data["graphs"]["collision"]["checks"] if c["clip"] == "loom"]
    assert {c["transform"]: c["verdict"] for c in loom} == {"none": "TP", "mirror": "TP",
                                                            "reverse": "TN"}
    assert (out / "robustness.md").read_text() == proc.stdout


@pytest.mark.parametrize("args, words", [
    (["--transforms", "half"], "unknown transform 'half'"),
    (["--transforms", "mirror", "--setting", "dim.peak=3"], "dim is not among the transforms"),
    (["--setting", "zoom.factor=-1", "--transforms", "zoom"], "factor must be > 0"),
])
def test_robustness_errors_are_one_line(tmp_path, args, words):
    folder = tmp_path / "clips"
    folder.mkdir()
    np.save(folder / "a.npy", np.zeros((3, 8, 8), np.float32))
    (folder / "labels.csv").write_text("clip,collision,light,contact_frame,notes\na,0,day,,\n")
    proc = cli("robustness", "collision", "--clips", str(folder), *args)
    assert proc.returncode == 2, proc.stderr
    assert words in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert "Traceback" not in proc.stderr


# --------------------------------------------------------------------------- real clips

#: (graph, clip, transform) -> what was measured where the graph fails the check today
REAL_XFAIL = {
    ("warning", "c02", "mirror"): "measured: no alarm on c02 as it is (FN), so the check "
                                  "has no verdict to keep",
    ("warning", "c13", "mirror"): "measured: no alarm on c13 as it is (FN), so the check "
                                  "has no verdict to keep",
    ("warning_features", "c13", "mirror"): "measured: no alarm on c13 as it is (FN), so the "
                                           "check has no verdict to keep",
    ("warning_frontal", "c13", "mirror"): "measured: no alarm on c13 as it is (FN), so the "
                                          "check has no verdict to keep",
    ("collision", "c13", "mirror"): "measured: no alarm on the mirrored clip (TP as it is, "
                                    "first alarm at frame 117, contact 118)",
}
REAL_CHECKS = [("c02", "mirror"), ("nc03", "mirror"), ("c13", "mirror")]


@pytest.mark.parametrize("graph_name, name, transform", [
    pytest.param(g, name, t, id=f"{g}-{name}-{t}",
                 marks=[pytest.mark.xfail(strict=True, reason=REAL_XFAIL[(g, name, t)])]
                 if (g, name, t) in REAL_XFAIL else [])
    for g in GRAPHS for name, t in REAL_CHECKS])
def test_real_clips_keep_their_verdict(crash_dir, graph_name, name, transform):
    """A few crash-folder clips (the crash_dir fixture skips without them), with the
    harness's own decoding and scoring."""
    from loomgraph.thesis.crash import load_clips
    from loomgraph.thesis.robustness import decode
    labels = {c.name: c for c in load_clips(crash_dir)}[name]
    frames, fps = decode(labels)
    g = graph(graph_name)
    base = check(g, labels, frames, fps, "none", expected="TP" if labels.collision else "TN")
    assert base.kept, described(base)
    expected = "TN" if transform == "reverse" else base.verdict
    c = check(g, labels, frames, fps, transform, expected=expected)
    assert c.kept, described(c)
