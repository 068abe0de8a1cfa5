import numpy as np
import pytest

from loomgraph.layers.hysteresis import Hysteresis

from .helpers import run


def gate(x, previous, t=5):
    (state,) = run(Hysteresis, [np.array([x], np.float64), np.array([previous])], t=t,
                   lower=20.0, upper=30.0)
    return bool(state[0])


def test_turns_on_at_upper_and_off_at_lower():
    assert gate(30.0, False) is True
    assert gate(20.0, True) is False


def test_keeps_its_state_inside_the_band():
    assert gate(25.0, True) is True
    assert gate(25.0, False) is False


def test_first_frame_uses_the_middle_of_the_band():
    assert gate(26.0, False, t=0) is True
    assert gate(24.0, True, t=0) is False


def test_thresholds_must_be_ordered():
    with pytest.raises(ValueError, match="below"):
        Hysteresis.Params(lower=5, upper=5)
