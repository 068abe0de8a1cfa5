import numpy as np

from loomgraph.layers.tonemap import Tonemap

from ._photo import context, dark_photo
from .helpers import run


def test_log_luminance_is_spread_over_the_range():
    dark = dark_photo()
    (out,) = run(Tonemap, [dark], ctx=context(dark))
    assert out.max() > 200 and out.mean() > 2 * dark.mean()


def test_black_image_stays_black():
    black = np.zeros((8, 10, 3), np.float32)
    (out,) = run(Tonemap, [black], ctx=context(black))
    assert np.all(out == 0)


def test_grey_stays_grey():
    grey = np.repeat(dark_photo().mean(axis=2, keepdims=True), 3, axis=2)
    (out,) = run(Tonemap, [grey], ctx=context(grey))
    assert np.allclose(out[..., 0], out[..., 1], atol=1e-3)
    assert np.allclose(out[..., 1], out[..., 2], atol=1e-3)
