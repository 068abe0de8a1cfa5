"""The example sweeps in examples/sweeps/ load and expand as their comments say."""

import pytest

from loomgraph.sweep import load_sweep

from ..conftest import CRASH, REPO

EXAMPLES = REPO / "examples" / "sweeps"


def test_noise_study():
    sweep = load_sweep(EXAMPLES / "noise_study.yaml")
    assert set(sweep.models) == {"without_G_D", "with_G", "with_D"}
    ks = sorted({t["item_params"]["k"] for t in sweep.tasks}, key=int)
    assert ks == ["0", "10", "20", "30", "40", "50"]
    assert len(sweep.tasks) == 3 * 6 * 3


def test_tpm_sensitivity():
    sweep = load_sweep(EXAMPLES / "tpm_sensitivity.yaml")
    keys = {k for p in sweep.points for k in p.values}
    assert keys == {"t_c", "lam", "nmp.beta"}
    assert all(len(p.values) == 1 for p in sweep.points)      # one parameter at a time


@pytest.mark.skipif(not CRASH.is_dir(), reason="needs ../shared/data/crash")
def test_crash_tuning_split():
    sweep = load_sweep(EXAMPLES / "crash_tuning.yaml")
    train = {i.label for i in sweep.datasets["train"]}
    holdout = {i.label for i in sweep.datasets["holdout"]}
    assert not train & holdout and len(train | holdout) == 12
    assert sweep.spec.tuning.train == "train" and sweep.spec.tuning.holdout == "holdout"
    assert sweep.points[0].label == "baseline" and len(sweep.points) == 41


@pytest.mark.skipif(not CRASH.is_dir(), reason="needs ../shared/data/crash")
def test_warning_features_cv():
    sweep = load_sweep(EXAMPLES / "warning_features_cv.yaml")
    assert set(sweep.models) == {"warning_features"}
    keys = {k for p in sweep.points for k in p.values}
    assert keys == {"looms.inlier_px", "warn.threshold"} and len(sweep.points) == 4
    assert len(sweep.datasets["clips"]) == 12


@pytest.mark.skipif(not CRASH.is_dir(), reason="needs ../shared/data/crash")
def test_warning_frontal_cv():
    sweep = load_sweep(EXAMPLES / "warning_frontal_cv.yaml")
    assert set(sweep.models) == {"warning_frontal"}
    keys = {k for p in sweep.points for k in p.values}
    assert keys == {"warn.threshold"} and len(sweep.points) == 4
    assert len(sweep.datasets["clips"]) == 12


@pytest.mark.skipif(not CRASH.is_dir(), reason="needs ../shared/data/crash")
def test_warning_frontal_ablations():
    sweep = load_sweep(EXAMPLES / "warning_frontal_ablations.yaml")
    assert set(sweep.models) == {"warning_frontal", "no_deformation_test", "one_patch_size",
                                 "no_course_test", "no_steadiness", "restarting_streak"}
    assert len(sweep.points) == 4 and len(sweep.tasks) == 6 * 4 * 12
