import numpy as np

from loomgraph.layers.spatiotemporal_summation import SpatiotemporalSummation

from .helpers import run


def test_summation_and_firing_eq_5_13_to_5_16():
    e = np.zeros((4, 5), np.float32)
    past = np.zeros((4, 5), np.float32)
    past[1, 1] = 0.8                          # the edge was at (1, 1) k frames ago
    e[1, 2] = 0.2                             # and is now one pixel to the right
    s, fired = run(SpatiotemporalSummation, [e, past, past])
    # S(1,2) = 0.2 + 0.8/8 - 0 = 0.3 <= 0.35; S(1,1) = 0 + 0 - 0.8
    assert np.isclose(s[1, 2], 0.3) and np.isclose(s[1, 1], -0.8)
    assert fired.sum() == 0
    e[1, 2] = 0.3                             # 0.3 + 0.1 = 0.4 > 0.35
    s, fired = run(SpatiotemporalSummation, [e, past, past])
    assert fired[1, 2] == 1.0 and fired.sum() == 1.0


def test_delayed_self_inhibition_cancels_flicker_in_place():
    e = np.full((4, 5), 0.5, np.float32)
    s, fired = run(SpatiotemporalSummation, [e, e, e])   # a static, uniform excitation
    assert np.allclose(s[1:3, 1:4], 0.5)                 # E + E·1 − E in the interior
