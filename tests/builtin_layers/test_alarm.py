import numpy as np
import pytest
from pydantic import ValidationError

from loomgraph.layers.alarm import Alarm

from .helpers import run


def window(*spikes):
    return np.array(spikes, dtype=bool).reshape(-1, 1)


def test_four_successive_spikes_eq_3_25():
    (alarm,) = run(Alarm, [window(1, 1, 1, 1)])
    assert alarm[0]
    (alarm,) = run(Alarm, [window(1, 1, 0, 1)])
    assert not alarm[0]


def test_four_of_five():
    (alarm,) = run(Alarm, [window(1, 0, 1, 1, 1)], n_sp=4, n_ts=5)
    assert alarm[0]


def test_n_sp_cannot_exceed_window():
    with pytest.raises(ValidationError):
        Alarm.Params(n_sp=5, n_ts=4)
