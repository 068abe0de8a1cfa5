import numpy as np

from loomgraph.layers.temporal_summation import TemporalSummation

from .helpers import run


def test_mean_of_three_s_cells_eq_5_17():
    one, zero = np.ones((4, 5), np.float32), np.zeros((4, 5), np.float32)
    (m,) = run(TemporalSummation, [one, zero, one])
    assert np.allclose(m, 2 / 3)
