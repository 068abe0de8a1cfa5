import numpy as np
import pytest

from loomgraph.layers.spike_frequency_adaptation import SpikeFrequencyAdaptation as SFA

from .helpers import CTX, run

A = 800 / (800 + CTX.dt_ms)
NO_VETO = np.zeros(2, bool)        # veto left unconnected: the engine gives False


def test_fast_rise_resets_to_a_kappa():
    (k,) = run(SFA, [np.array([[0.9], [0.8]]), np.array([0.6]), NO_VETO])
    assert k[0] == pytest.approx(A * 0.9)


def test_slow_rise_adapts():
    (k,) = run(SFA, [np.array([[0.901], [0.9]]), np.array([0.7]), NO_VETO])
    assert k[0] == pytest.approx(A * (0.7 + 0.001))


def test_floor():
    (k,) = run(SFA, [np.array([[0.5], [0.6]]), np.array([0.5]), NO_VETO])
    assert k[0] == 0.5


def test_veto_holds_the_floor_and_the_next_rise_starts_from_one_half():
    """LGMDs.cs: a vetoed frame sets K̂ = 0.5 and κ = 0.5, so the next frame's rise is
    κ(t) − 0.5 (here a fast rise: K̂ = a·κ)."""
    (k,) = run(SFA, [np.array([[0.9], [0.8]]), np.array([0.8]), np.array([True, False])])
    assert k[0] == 0.5
    kappa = np.array([[0.9], [0.899]])
    (k,) = run(SFA, [kappa, np.array([0.5]), np.array([False, True])])
    assert k[0] == pytest.approx(A * 0.9)                # rise 0.4 from 0.5: fast
    (k,) = run(SFA, [kappa, np.array([0.5]), NO_VETO])
    assert k[0] == 0.5                                   # rise 0.001: adapts to the floor
