import numpy as np

from loomgraph.layers.temporal_differencing import TemporalDifferencing

from .helpers import run


def test_absolute_difference_and_threshold():
    lum = np.stack([np.full((4, 5), 20, np.float32), np.full((4, 5), 35, np.float32)])
    lum[0, 0, 0] = 40
    d, cue = run(TemporalDifferencing, [lum], t=3)
    assert d[0, 0] == 5 and d[1, 1] == 15
    assert cue[0, 0] == 0 and cue[1, 1] == 1


def test_nothing_at_the_first_frame():
    lum = np.stack([np.full((4, 5), 200, np.float32), np.zeros((4, 5), np.float32)])
    d, cue = run(TemporalDifferencing, [lum], t=0)
    assert np.all(d == 0) and np.all(cue == 0)
