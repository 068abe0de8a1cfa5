import numpy as np

from loomgraph.layers.rectification import OnOff

from .helpers import run


def test_on_off_split_eq_3_4_3_5():
    p = np.array([[-3, 0, 2, 5, -1]] * 4, np.float32)
    on, off = run(OnOff, [p])
    assert np.array_equal(on, np.maximum(p, 0))
    assert np.array_equal(off, np.maximum(-p, 0))
