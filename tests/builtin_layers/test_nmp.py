import math

import numpy as np
import pytest

from loomgraph.layers.nmp import NormalisedMembranePotential as NMP

from .helpers import CTX, run


def test_exponential_eq_3_23_uses_n_cell_of_the_frame():
    (out,) = run(NMP, [np.array([1000.0])])
    assert out[0] == pytest.approx(1 - math.exp(-1000 / (0.25 * CTX.n_cell)))


def test_sigmoid():
    (out,) = run(NMP, [np.array([0.0])], activation="sigmoid")
    assert out[0] == pytest.approx(0.5)
