import numpy as np

from loomgraph.layers.fu_summation import FuSummation

from .helpers import run


def test_on_channel_and_threshold():
    on = np.zeros((4, 5), np.float32)
    on[1:3, 1:4] = 100.0
    zero = np.zeros((4, 5), np.float32)
    s, g = run(FuSummation, [on, zero, zero, zero])
    # no past ON and no OFF: S = ON where ON ≥ 30; G = S ⊛ MEAN9
    assert np.allclose(s, on)
    assert np.isclose(g[2, 2], 600 / 9)


def test_off_channel_spread_minus_its_past():
    off = np.full((4, 5), 40.0, np.float32)
    zero = np.zeros((4, 5), np.float32)
    s, _ = run(FuSummation, [zero, zero, off, np.full((4, 5), 10.0, np.float32)])
    # interior cells: W8 sums to 1.5, so S_off = 60 − 10
    assert np.isclose(s[1, 1], 50.0)
    s, _ = run(FuSummation, [zero, zero, off, np.full((4, 5), 40.0, np.float32)])
    assert s[1, 1] == 0.0                                 # 20 < 30: dropped
