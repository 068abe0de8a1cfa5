import numpy as np

from loomgraph.layers.tanaka import Tanaka, gradient_gain, integrate_in_range

from ._photo import context, dark_photo
from .helpers import run


def test_dark_regions_get_the_larger_gain():
    y = np.concatenate([np.full((8, 8), 0.05), np.full((8, 8), 0.9)], axis=1)
    gain = gradient_gain(y, 0.5, 1.0, 4.0, 1 / 255)
    assert gain[4, 1] > gain[4, 14] >= 1.0
    assert gain.max() <= 4.0


def test_integration_respects_the_intensity_range():
    base = np.full((6, 7), 0.9)
    gx = np.zeros((6, 7))
    gx[:, :-1] = 0.3                             # gradients that would climb far above 1
    out = integrate_in_range(base, gx, np.zeros((6, 7)), 0.05, 0.0, 1.0, 500)
    assert out.min() >= 0.0 and out.max() <= 1.0
    assert np.all(np.diff(out, axis=1) >= -1e-9)  # the gradient's direction survives


def test_brightens_a_dark_photograph():
    dark = dark_photo()
    (out,) = run(Tanaka, [dark], ctx=context(dark))
    assert out.mean() > 1.5 * dark.mean()
