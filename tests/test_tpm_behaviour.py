"""The behaviour the thesis reports for TPM (MODELS.md §6), at 96 × 128 and 30 fps."""

import pytest

import loomgraph
from loomgraph.stimuli import generate

from loomgraph.stimuli.events import BACKGROUNDS, SPEEDS, translating_event

from .conftest import GRAPHS
from .tpm_checks import (check_alarms_on_looming, check_no_alarm, check_no_spike,
                         check_nmp_follows_the_spec)


@pytest.fixture(scope="module")
def tpm():
    return loomgraph.load(GRAPHS / "tpm.yaml")


@pytest.fixture(scope="module")
def tpm_no_competition():
    return loomgraph.load(GRAPHS / "tpm_no_competition.yaml")


@pytest.mark.parametrize("polarity", ["dark", "light"])
@pytest.mark.parametrize("speed", SPEEDS)
@pytest.mark.parametrize("background", BACKGROUNDS)
def test_looming_disk_alarms_on_every_background_and_polarity(tpm, background, speed, polarity):
    """Table 3.2 (D_R = 1): the alarm comes while the disk still grows.  Measured margin
    (last growth frame − alarm frame): 2 to 13 frames; 2 at I_b 0.25, 30 px/s, both
    polarities."""
    check_alarms_on_looming(tpm, background, polarity, speed)


def test_looming_response_is_one_sided(tpm):
    """Fig. 3.7(a): a dark looming disk excites the OFF channel only."""
    result = tpm.run(generate("looming"), fps=30)
    assert result.outputs["ss_off"].sum() > 0
    assert result.outputs["ss_on"].sum() < 0.01 * result.outputs["ss_off"].sum()


@pytest.mark.parametrize("speed", [10, 20, 30, 100])
def test_translating_disk_with_loom_like_speed_does_not_alarm(tpm, speed):
    """Table 3.2 (F_A = 0).  The margin is in spikes (B6 needs n_sp = 4 successive ones):
    measured longest runs 0, 3, 2, 1 — the 20 px/s disk is one spike from an alarm.  (At
    10 px/s the peak NMP is 0.6997, 3·10⁻⁴ under T_s; that is a spike margin, not the alarm's.)"""
    check_no_alarm(tpm, "translating", {"diameter": 20, "speed": speed})


@pytest.mark.parametrize("speed", [10, 20, 30])
def test_four_disks_diverging_from_the_centre_do_not_alarm(tpm, speed):
    """Table 3.2: measured peak NMP 0.51, 0.53, 0.58 — no spike at all."""
    assert check_no_spike(tpm, "diverging", {"count": 4, "diameter": 5, "speed": speed}) > 0.1


@pytest.mark.parametrize("spatial_frequency", [2, 5, 10, 20, 40])
def test_no_spike_for_gratings_over_spatial_frequency(tpm, spatial_frequency):
    """Fig. 3.10(a): spatial-frequency sweep at 10 Hz (measured peak NMP ≤ 10⁻⁵)."""
    check_no_spike(tpm, "grating", {"spatial_frequency": spatial_frequency,
                                    "temporal_frequency": 10})


@pytest.mark.parametrize("temporal_frequency", [1, 5, 10, 20, 25])
def test_no_spike_for_gratings_over_temporal_frequency(tpm, temporal_frequency):
    """Fig. 3.10(b): temporal-frequency sweep at 20 cycles per image width (60 fps)."""
    check_no_spike(tpm, "grating", {"spatial_frequency": 20,
                                    "temporal_frequency": temporal_frequency}, fps=60)


@pytest.mark.parametrize("stimulus, overrides", [
    ("looming", {}), ("looming", {"background_lum": 64}), ("looming", {"object_lum": 255,
                                                                        "background_lum": 0}),
    ("translating", translating_event(20).overrides),
    ("diverging", {"count": 4, "diameter": 5, "speed": 30}),
])
def test_nmp_curve_follows_models_md(tpm, stimulus, overrides):
    """The NMP curves of Fig. 3.12 as MODELS.md defines TPM, from an independent numpy
    reading (tests/tpm_checks.py): measured agreement 3·10⁻⁸ to 5·10⁻⁸."""
    check_nmp_follows_the_spec(tpm, stimulus, overrides)


@pytest.mark.parametrize("speed", [20, 30, 100])
def test_without_competition_the_translating_disk_alarms(tpm, tpm_no_competition, speed):
    """The ablation: competition is what rejects translation."""
    frames = generate("translating", {"diameter": 20, "speed": speed})
    assert tpm.run(frames, fps=30).alarm_frame is None
    assert tpm_no_competition.run(frames, fps=30).alarm_frame is not None


def test_ablation_graphs_differ_from_tpm_only_by_graph_edits(tpm, tpm_no_competition):
    no_denoise = loomgraph.load(GRAPHS / "tpm_no_denoise.yaml")
    assert {n.layer.name for n in no_denoise.nodes.values()} == \
        {n.layer.name for n in tpm.nodes.values()} - {"denoise"}
    changed = [name for name, node in tpm.nodes.items()
               if node.params != tpm_no_competition.nodes[name].params]
    assert changed == ["competition"]
    # and the ablation runs: without D the looming disk still alarms
    assert no_denoise.run(generate("looming"), fps=30).alarm_frame is not None
