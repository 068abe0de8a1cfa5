import numpy as np

from loomgraph.layers.membrane_sum import MembraneSum

from .helpers import run


def test_sums_absolute_values_eq_6_22():
    x = np.zeros((4, 5), np.float32)
    x[0, 0], x[1, 2], x[3, 4] = 2.0, -3.5, 1.0
    (mp,) = run(MembraneSum, [x])
    assert mp[0] == 6.5
