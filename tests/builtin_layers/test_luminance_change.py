import math

import numpy as np

from loomgraph.layers.luminance_change import LuminanceChange

from .helpers import run


def frames(*values):
    return np.stack([np.full((4, 5), v, np.float32) for v in values])  # newest first


def test_change_plus_persistence_yue_rind():
    past = frames(8.0)                                   # P(t − 1)
    (p,) = run(LuminanceChange, [frames(50, 30), past], t=3)
    assert np.allclose(p, 20 + 8.0 / (1 + math.e))       # p_1 = 1 / (1 + e^μ), μ = 1


def test_no_change_at_the_first_frame():
    (p,) = run(LuminanceChange, [frames(200, 0), frames(0)], t=0)
    assert np.all(p == 0)


def test_rind_bramwell_absolute_change_without_persistence():
    (p,) = run(LuminanceChange, [frames(30, 50), frames(100)], t=3, n_p=0, absolute=True)
    assert np.allclose(p, 20)
