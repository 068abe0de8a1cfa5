import numpy as np

from loomgraph.layers.summation import Summation

from .helpers import run


def test_tpm_rectified_difference_eq_3_16():
    e = np.full((4, 5), 5.0, np.float32)
    li = np.full((4, 5), 7.0, np.float32)
    li[0, 0] = 1.0
    (s,) = run(Summation, [e, li])
    assert s[0, 0] == 4.0 and s[1, 1] == 0.0


def test_signed_weighted_difference_eq_6_21():
    e = np.full((4, 5), 5.0, np.float32)
    li = np.full((4, 5), 20.0, np.float32)
    (s,) = run(Summation, [e, li], w_i=0.3, rectify=False)
    assert np.allclose(s, -1.0)
