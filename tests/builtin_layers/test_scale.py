import numpy as np

from loomgraph.layers.scale import Scale

from .helpers import run


def test_motion_cues_to_grey_levels():
    m = np.zeros((4, 5), np.float32)
    m[1, 1], m[2, 3] = 1.0, 1.0 / 3.0
    (y,) = run(Scale, [m], gain=255.0)
    assert y[1, 1] == 255.0 and abs(y[2, 3] - 85.0) < 1e-4 and y[0, 0] == 0.0
