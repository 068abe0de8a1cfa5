import numpy as np
import pytest

from loomgraph.layers.competition import Competition

from .helpers import run


def frames(on_total, off_total):
    on = np.zeros((4, 5), np.float32)
    off = np.zeros((4, 5), np.float32)
    on[0, 0], off[0, 0] = on_total, off_total
    return [on, off]


def test_one_sided_response_passes_eq_3_22():
    mp, ss_on, ss_off = run(Competition, frames(0.5, 300.0))
    assert ss_on[0] == 0.5 and ss_off[0] == 300.0
    assert mp[0] == pytest.approx(299.5)        # C_min ≤ 1: C_max − C_min


def test_paired_on_off_response_is_suppressed():
    mp, _, _ = run(Competition, frames(300.0, 250.0))
    assert mp[0] == pytest.approx(300 / 250 - 1)  # C_min > 1: C_max / C_min − 1


def test_sum_ablation():
    mp, _, _ = run(Competition, frames(300.0, 250.0), mode="sum")
    assert mp[0] == pytest.approx(550.0)


def test_subtractive_mode_keeps_the_margin_of_the_dominant_channel():
    mp, _, _ = run(Competition, frames(300.0, 250.0), mode="subtractive")
    assert mp[0] == pytest.approx(50.0)
    mp, _, _ = run(Competition, frames(250.0, 300.0), mode="subtractive", w_min=0.5)
    assert mp[0] == pytest.approx(175.0)
    mp, _, _ = run(Competition, frames(100.0, 300.0), mode="subtractive", w_min=4.0)
    assert mp[0] == 0.0
