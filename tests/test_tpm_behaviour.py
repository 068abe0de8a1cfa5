"""The behaviour the thesis reports for TPM (MODELS.md §6), at 96 × 128 and 30 fps."""

import numpy as np
import pytest

import loomgraph
from loomgraph.stimuli import generate

from .conftest import GRAPHS


@pytest.fixture(scope="module")
def tpm():
    return loomgraph.load(GRAPHS / "tpm.yaml")


@pytest.fixture(scope="module")
def tpm_no_competition():
    return loomgraph.load(GRAPHS / "tpm_no_competition.yaml")


@pytest.mark.parametrize("background", [255, 191, 128, 64])
def test_looming_black_disk_alarms_on_every_background(tpm, background):
    frames = generate("looming", {"background_lum": background, "object_lum": 0})
    result = tpm.run(frames, fps=30)
    assert result.alarm_frame is not None
    # the alarm comes while the disk is still growing, before it reaches 40 px
    assert result.alarm_frame < len(frames) - 1


def test_looming_white_disk_on_black_alarms(tpm):
    frames = generate("looming", {"background_lum": 0, "object_lum": 255})
    assert tpm.run(frames, fps=30).alarm_frame is not None


def test_looming_response_is_one_sided(tpm):
    """Fig. 3.7(a): a dark looming disk excites the OFF channel only."""
    result = tpm.run(generate("looming"), fps=30)
    assert result.outputs["ss_off"].sum() > 0
    assert result.outputs["ss_on"].sum() < 0.01 * result.outputs["ss_off"].sum()


@pytest.mark.parametrize("speed", [10, 20, 30, 100])
def test_translating_disk_with_loom_like_speed_does_not_alarm(tpm, speed):
    frames = generate("translating", {"diameter": 20, "speed": speed})
    assert tpm.run(frames, fps=30).alarm_frame is None


@pytest.mark.parametrize("speed", [10, 20, 30])
def test_four_disks_diverging_from_the_centre_do_not_alarm(tpm, speed):
    frames = generate("diverging", {"count": 4, "diameter": 5, "speed": speed})
    assert tpm.run(frames, fps=30).alarm_frame is None


@pytest.mark.parametrize("spatial_frequency", [2, 5, 10, 20, 40])
def test_no_spike_for_gratings_over_spatial_frequency(tpm, spatial_frequency):
    """Fig. 3.10(a): spatial-frequency sweep at 10 Hz."""
    frames = generate("grating", {"spatial_frequency": spatial_frequency, "temporal_frequency": 10})
    assert not tpm.run(frames, fps=30).outputs["spike"].any()


@pytest.mark.parametrize("temporal_frequency", [1, 5, 10, 20, 25])
def test_no_spike_for_gratings_over_temporal_frequency(tpm, temporal_frequency):
    """Fig. 3.10(b): temporal-frequency sweep at 20 cycles per image width (60 fps)."""
    frames = generate("grating", {"spatial_frequency": 20, "temporal_frequency": temporal_frequency},
                      fps=60)
    assert not tpm.run(frames, fps=60).outputs["spike"].any()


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
