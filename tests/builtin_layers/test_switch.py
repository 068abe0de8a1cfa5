import numpy as np

from loomgraph.layers.switch import SwitchFlag, SwitchFrame, SwitchScalar

from .helpers import run


def test_scalar_and_flag_switches():
    on, off = np.array([True]), np.array([False])
    (out,) = run(SwitchScalar, [on, np.array([1.5]), np.array([-2.0])])
    assert out[0] == 1.5
    (out,) = run(SwitchScalar, [off, np.array([1.5]), np.array([-2.0])])
    assert out[0] == -2.0
    (out,) = run(SwitchFlag, [off, on, off])
    assert not out[0]


def test_frame_switch():
    a, b = np.ones((4, 5), np.float32), np.zeros((4, 5), np.float32)
    (out,) = run(SwitchFrame, [np.array([True]), a, b])
    assert np.all(out == 1)
    (out,) = run(SwitchFrame, [np.array([False]), a, b])
    assert np.all(out == 0)
