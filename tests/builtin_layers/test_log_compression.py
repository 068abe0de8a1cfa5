import numpy as np

from loomgraph.layers.log_compression import LogCompression

from .helpers import run


def test_lambda_log10_one_plus_s_eq_3_17():
    s = np.array([[0, 9, 99, 999, -5]] * 4, np.float32)
    (out,) = run(LogCompression, [s])
    assert np.allclose(out[0], [0, 50, 100, 150, 0])
