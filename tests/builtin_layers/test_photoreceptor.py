import numpy as np

from loomgraph.layers.photoreceptor import Photoreceptor

from .helpers import CTX, run


def test_weighted_change_eq_3_1_to_3_3():
    lum = np.stack([np.full((4, 5), v, np.float32) for v in (40, 30, 10, 0)])  # newest first
    (p,) = run(Photoreceptor, [lum], t=10)
    w = np.exp(-0.04 * np.arange(3) * CTX.dt_ms)
    expected = (w[0] * 10 + w[1] * 20 + w[2] * 10) / w.sum()
    assert np.allclose(p, expected, rtol=1e-5)


def test_no_change_before_the_clip_starts():
    lum = np.stack([np.full((4, 5), v, np.float32) for v in (200, 0, 0, 0)])
    (p,) = run(Photoreceptor, [lum], t=0)      # L'(0) = 0 by definition
    assert np.all(p == 0)
    (p,) = run(Photoreceptor, [lum], t=1)      # only L'(1) exists
    w = np.exp(-0.04 * np.arange(3) * CTX.dt_ms)
    assert np.allclose(p, 200 * w[0] / w.sum())


def test_n_p_1_is_the_plain_change():
    lum = np.stack([np.full((4, 5), 90, np.float32), np.full((4, 5), 100, np.float32)])
    (p,) = run(Photoreceptor, [lum], t=3, n_p=1)
    assert np.allclose(p, -10)
