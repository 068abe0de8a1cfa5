import numpy as np

from loomgraph.layers.lateral_inhibition import LateralInhibition

from .helpers import run


def test_ring8_spreads_to_the_eight_neighbours_eq_3_15():
    x = np.zeros((4, 5), np.float32)
    x[1, 2] = 8.0
    (li,) = run(LateralInhibition, [x])
    expected = np.zeros((4, 5), np.float32)
    expected[0:3, 1:4] = 1.0
    expected[1, 2] = 0.0
    assert np.allclose(li, expected)


def test_w8_weights_sides_double_and_pads_with_zero():
    x = np.zeros((4, 5), np.float32)
    x[0, 0] = 8.0
    (li,) = run(LateralInhibition, [x], weights="w8")
    assert li[0, 1] == 2.0 and li[1, 0] == 2.0 and li[1, 1] == 1.0 and li[0, 0] == 0.0
    assert li.sum() == 5.0   # corner cell: three of its eight neighbours lie inside
