import numpy as np

from loomgraph.layers.fu_on_off import FuOnOff

from .helpers import run


def test_threshold_and_residual():
    p = np.array([[5.0, -5.0, 0.05, -0.05, 0.0]] * 4, np.float32)
    on_past = np.full((4, 5), 10.0, np.float32)
    off_past = np.full((4, 5), 20.0, np.float32)
    on, off = run(FuOnOff, [p, on_past, off_past])
    assert np.allclose(on[0], [5 + 1, 1, 1, 1, 1])       # P·[P ≥ 0.1] + 0.1·ON(t−1)
    assert np.allclose(off[0], [2, 5 + 2, 2, 2, 2])      # |P|·[P < −0.1] + 0.1·OFF(t−1)
