import math

import numpy as np

from loomgraph.layers.luminance_change import LuminanceChange

from .helpers import run


def frames(*values):
    return np.stack([np.full((4, 5), v, np.float32) for v in values])  # newest first


def test_change_plus_persistence_yue_rind():
    past = frames(8.0)                                   # P(t − 1)
    (p,) = run(LuminanceChange, [frames(50, 30), past], t=3)
    assert np.allclose(p, 20 + 8.0 / (1 + math.e))       # p_1 = 1 / (1 + e^μ), μ = 1


def test_no_change_at_the_first_frame():
    (p,) = run(LuminanceChange, [frames(200, 0), frames(0)], t=0)
    assert np.all(p == 0)


def test_rind_bramwell_absolute_change_without_persistence():
    (p,) = run(LuminanceChange, [frames(30, 50), frames(100)], t=3, n_p=0, absolute=True)
    assert np.allclose(p, 20)


def test_lgmd_m_reading_two_past_frames_at_one_half_and_no_first_change():
    """LGMD.m (fuqinbing/pLGMD): P = ΔL + 0.5·P(t−1) + 0.5·P(t−2) is n_p = 2, μ = 0; its
    loop starts at the third frame, so the change at frame 1 is dropped (start = 2)."""
    (p,) = run(LuminanceChange, [frames(50, 30), frames(8.0, 4.0)], t=3, n_p=2, mu=0)
    assert np.allclose(p, 20 + 0.5 * 8 + 0.5 * 4)
    (first,) = run(LuminanceChange, [frames(200, 0), frames(0, 0)], t=1, start=2)
    assert np.all(first == 0)
    (second,) = run(LuminanceChange, [frames(200, 0), frames(0, 0)], t=2, start=2)
    assert np.allclose(second, 200)
