import numpy as np
import pytest

from loomgraph.layers.spike_frequency_adaptation import SpikeFrequencyAdaptation as SFA

from .helpers import CTX, run

A = 800 / (800 + CTX.dt_ms)


def test_fast_rise_resets_to_a_kappa():
    (k,) = run(SFA, [np.array([[0.9], [0.8]]), np.array([0.6])])
    assert k[0] == pytest.approx(A * 0.9)


def test_slow_rise_adapts():
    (k,) = run(SFA, [np.array([[0.901], [0.9]]), np.array([0.7])])
    assert k[0] == pytest.approx(A * (0.7 + 0.001))


def test_floor():
    (k,) = run(SFA, [np.array([[0.5], [0.6]]), np.array([0.5])])
    assert k[0] == 0.5
