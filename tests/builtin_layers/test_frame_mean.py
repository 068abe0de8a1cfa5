import numpy as np

from loomgraph.layers.frame_mean import FrameMean

from .helpers import run


def test_mean_of_all_pixels():
    x = np.zeros((4, 5), np.float32)
    x[0, :] = 10.0
    (m,) = run(FrameMean, [x])
    assert m[0] == 2.5
