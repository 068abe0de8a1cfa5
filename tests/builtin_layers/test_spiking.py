import numpy as np

from loomgraph.layers.spiking import Spiking

from .helpers import run


def test_spike_above_threshold_eq_3_24():
    (spike,) = run(Spiking, [np.array([0.71]), np.array([False])])
    assert spike[0]
    (spike,) = run(Spiking, [np.array([0.7]), np.array([False])])
    assert not spike[0]


def test_feed_forward_inhibition_suppresses_the_spike():
    (spike,) = run(Spiking, [np.array([0.99]), np.array([True])])
    assert not spike[0]
