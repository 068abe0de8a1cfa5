"""Dim light (thesis chapters 4-6): dark adaptation, DLMCE and the dim-light LGMD1 model.

Exactness against MODELS.md R3 and every thesis behaviour of MODELS.md §6 for these models, as
named tests.  The measured numbers themselves are in `loomgraph reproduce chapter4|5|6`.
"""

import cv2
import numpy as np
import pytest

import loomgraph
from loomgraph.enhance import enhance_image
from loomgraph.metrics.contrast import rms_contrast
from loomgraph.metrics.loe import loe
from loomgraph.metrics.motion_cues import sequence_scores
from loomgraph.stimuli import generate
from loomgraph.stimuli.camera import darken_and_record
from loomgraph.stimuli.ground_truth import motion_ground_truth

from .conftest import GRAPHS

FPS = 120.0
SIZE = (96, 128)


def graph(stem):
    return loomgraph.load(GRAPHS / f"{stem}.yaml")


def r3(channel, n, scale):
    i = channel.astype(np.float64)
    psi = i ** n
    psi = psi / (psi + i.mean())
    return scale * (psi - psi.min()) / (psi.max() - psi.min())


# --------------------------------------------------------------------------- dark adaptation


def test_dark_adaptation_matches_the_formulas_exactly_in_colour():
    rng = np.random.default_rng(0)
    for _ in range(3):
        img = rng.integers(0, rng.integers(20, 256), (37, 53, 3)).astype(np.uint8)
        out = enhance_image(img)
        for c, n in enumerate((0.6, 0.5, 0.4)):
            np.testing.assert_array_equal(out[..., c], np.floor(r3(img[..., c], n, 255) + 0.5))


def test_dark_adaptation_matches_the_formulas_in_grey_to_rounding():
    rng = np.random.default_rng(1)
    frames = rng.integers(0, 60, (4, 24, 32)).astype(np.float32)
    r = graph("dlmce").run(frames, fps=FPS, size=(24, 32), probes=["dark_adaptation.l_o"])
    for f, l_o in zip(frames, r.probes["dark_adaptation.l_o"]):
        np.testing.assert_allclose(l_o, r3(f, 0.4, 1.0), rtol=0, atol=1e-7)  # float32 rounding


def test_lookup_table_and_float_paths_agree():
    rng = np.random.default_rng(2)
    img = rng.integers(0, 256, (40, 30, 3)).astype(np.uint8)
    g = graph("dark_adaptation")
    lut = g.run(img[None], size=img.shape[:2]).outputs["enhanced"]
    flt = g.with_params({"dark_adaptation.lookup": False}).run(img[None], size=img.shape[:2])
    np.testing.assert_array_equal(lut, flt.outputs["enhanced"])
    grey = rng.integers(0, 256, (3, 24, 32)).astype(np.float32)
    d = graph("dlmce")
    a = d.run(grey, fps=FPS, size=(24, 32), probes=["dark_adaptation.l_o"])
    b = d.with_params({"dark_adaptation.lookup": False}).run(grey, fps=FPS, size=(24, 32),
                                                              probes=["dark_adaptation.l_o"])
    np.testing.assert_array_equal(a.probes["dark_adaptation.l_o"], b.probes["dark_adaptation.l_o"])


def curve(n, mean):
    from loomgraph.layers.dark_adaptation import normalised_response
    psi = np.array([normalised_response(float(v), n, mean) for v in range(256)])
    return (psi - psi.min()) / (psi.max() - psi.min())


def test_fig_4_6_and_5_5_dark_inputs_are_raised_most():
    out = curve(0.4, 10.0)
    gain = out[1:] * 255 / np.arange(1, 256)
    assert gain[4] > gain[49] > gain[199] > 1           # the darker the input, the larger the gain
    assert out[10] > 0.4                                 # grey level 10 of 255 is lifted past 0.4


def test_fig_5_5_n_0_4_gives_the_most_consistent_curves():
    spread = {n: np.mean(np.ptp([curve(n, m) for m in (1.0, 50.0, 150.0)], axis=0))
              for n in (0.4, 0.5, 0.6)}
    assert min(spread, key=spread.get) == 0.4


def test_fig_4_5_the_fourth_combination_varies_least_across_channels():
    from loomgraph.layers.dark_adaptation import normalised_response
    combos = ((0.9, 0.5, 0.1), (0.8, 0.5, 0.2), (0.7, 0.5, 0.3), (0.6, 0.5, 0.4))
    spread = [np.mean(np.ptp([[normalised_response(float(v), n, 50.0) for v in range(256)]
                              for n in combo], axis=0)) for combo in combos]
    assert int(np.argmin(spread)) == 3


def test_fig_5_7_dark_adaptation_raises_the_rms_contrast_of_dim_gratings():
    from loomgraph.reproduce.chapter5_02_fig5_6_5_7_gratings import L_LAYER, grating
    g = loomgraph.loads(L_LAYER)
    for mean in (15.0, 31.0):
        for contrast in (0.07, 0.18, 0.35):
            img = grating(mean, contrast)
            assert rms_contrast(enhance_image(img, g)) > 1.5 * rms_contrast(img)


@pytest.mark.parametrize("baseline", ["clahe", "hdr", "lime"])
def test_table_4_2_dark_adaptation_has_a_lower_loe_than(baseline):
    """Average LOE on two camera-darkened photographs (dark and very dark), at 1/4 size.

    BIMEF comes close (see `loomgraph reproduce chapter4`); at full size the dark
    adaptation has the lowest average of all the methods.
    """
    from loomgraph.reproduce._dim_light import darkened_photo, photo
    if not (GRAPHS / f"enhance_{baseline}.yaml").exists():
        pytest.skip(f"graphs/enhance_{baseline}.yaml is not there")
    other = graph(f"enhance_{baseline}")
    ours, theirs = [], []
    for name in ("astronaut", "coffee"):
        ref = cv2.resize(photo(name), None, fx=0.25, fy=0.25, interpolation=cv2.INTER_AREA)
        for condition in ("dark", "very dark"):
            dark = darkened_photo(name, condition, scale=0.25)
            ours.append(loe(enhance_image(dark), ref))
            theirs.append(loe(enhance_image(dark, other), ref))
    assert np.mean(ours) < np.mean(theirs)


# --------------------------------------------------------------------------- DLMCE


TD = """
loomgraph: 1
name: td
fps: 120
size: [96, 128]
inputs: {luminance: frame}
nodes:
  td: {layer: temporal_differencing, inputs: {luminance: luminance}}
outputs: {d: td.d}
"""


@pytest.fixture(scope="module")
def cue_scores():
    """DLMCE and the best TD threshold on dim disks recorded with ~25 photons at white."""
    dlmce, td = graph("dlmce"), loomgraph.loads(TD)
    found = {}
    for motion in ("looming", "translating"):
        normal = generate(motion, {"approach_frames": 120} if motion == "looming" else {},
                          size=SIZE, fps=FPS)
        dim = darken_and_record(normal, peak=25, photons=25, seed=3)
        truth = motion_ground_truth(normal, window=5)
        m = dlmce.run(dim, fps=FPS).outputs["m"]
        d = td.run(dim, fps=FPS).outputs["d"]
        best_td = max((sequence_scores(d > th, truth) for th in (1, 2, 4, 8, 12, 16, 24, 32, 48)),
                      key=lambda s: s.f_measure)
        found[motion] = (sequence_scores(m > 0, truth), best_td)
    return found


@pytest.mark.parametrize("motion", ["looming", "translating"])
def test_table_5_2_dlmce_f_measure_is_at_least_twice_the_best_temporal_differencing(cue_scores, motion):
    dlmce, td = cue_scores[motion]
    assert dlmce.f_measure >= 2 * td.f_measure
    assert dlmce.f_measure > 0.1


@pytest.mark.parametrize("motion", ["looming", "translating"])
def test_table_5_2_dlmce_finds_more_true_cues_than_temporal_differencing(cue_scores, motion):
    dlmce, td = cue_scores[motion]
    assert dlmce.n_cues > td.n_cues


def test_dlmce_motion_cues_lie_in_zero_one():
    frames = darken_and_record(generate("translating", size=(24, 32), fps=FPS), peak=25,
                               photons=25, seed=0)
    m = graph("dlmce").run(frames, fps=FPS, size=(24, 32)).outputs["m"]
    assert set(np.unique(np.round(3 * m)).tolist()) <= {0.0, 1.0, 2.0, 3.0}


# --------------------------------------------------------------------------- chapter 6


@pytest.fixture(scope="module")
def dim_looming():
    """A black disk looming on a brick wall, 200 frames at 120 fps, very dim (peak 25),
    recorded with one photo-electron per grey level."""
    normal = generate("looming", {"background_texture": "brick", "approach_frames": 195},
                      size=SIZE, fps=FPS)
    return darken_and_record(normal, peak=25, photons=25, seed=11)


def test_chapter_6_dim_light_model_alarms_on_dim_looming_disks(dim_looming):
    r = graph("dim_light_lgmd").run(dim_looming, fps=FPS)
    assert r.alarm_frame is not None
    assert r.alarm_frame >= len(dim_looming) / 2        # in the second half of the approach


def test_chapter_6_yue_rind_responds_little_to_dim_looming(dim_looming):
    if not (GRAPHS / "yue_rind_2006.yaml").exists():
        pytest.skip("graphs/yue_rind_2006.yaml is not there")
    assert graph("yue_rind_2006").run(dim_looming, fps=FPS).alarm_frame is None


def test_chapter_6_rind_bramwell_gives_no_timely_alarm_on_dim_looming(dim_looming):
    if not (GRAPHS / "rind_bramwell.yaml").exists():
        pytest.skip("graphs/rind_bramwell.yaml is not there")
    alarm = graph("rind_bramwell").run(dim_looming, fps=FPS).alarm_frame
    assert alarm is None or alarm < len(dim_looming) / 2


def test_chapter_6_dim_light_model_alarms_on_the_night_collision_clip(crash_dir):
    """c01 (night, collision): the model alarms, as on the thesis' dim clips.  Under the crash
    folder's rule the alarm is premature (ego-motion; see reproduce chapter6)."""
    from loomgraph.media import open_source
    r = graph("dim_light_lgmd").run(open_source(crash_dir / "c01.mp4"))
    assert r.alarm_frame is not None
