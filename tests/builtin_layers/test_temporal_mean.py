import numpy as np

from loomgraph.layers.temporal_mean import TemporalMean

from .helpers import run


def test_mean_of_the_last_m_frames_eq_5_12():
    p = np.stack([np.full((4, 5), v, np.float32) for v in (0.9, 0.3, 0.0)])
    (e,) = run(TemporalMean, [p])
    assert np.allclose(e, 0.4)
