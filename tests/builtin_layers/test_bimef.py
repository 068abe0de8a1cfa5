import numpy as np

from loomgraph.layers.bimef import Bimef, bimef_enhance, brightness_transfer, image_entropy

from ._photo import context, dark_photo
from .helpers import run


def test_brightness_transfer_function():
    p = np.linspace(0, 1, 11)
    assert np.allclose(brightness_transfer(p, 1.0, -0.3293, 1.1258), p)     # k = 1: identity
    brighter = brightness_transfer(p, 4.0, -0.3293, 1.1258)
    assert np.all(brighter[1:] > p[1:])


def test_entropy_of_a_uniform_ramp():
    assert np.isclose(image_entropy(np.linspace(0, 1, 256)), 8.0)


def test_fusion_brightens_the_dark_parts():
    dark = dark_photo()
    out, k = bimef_enhance(dark, mu=0.5, a=-0.3293, b=1.1258, lam=0.5, window=5,
                           sharpness=1e-3, dark=0.5, k_max=7.0)
    assert 1.0 < k <= 7.0
    (via_layer,) = run(Bimef, [dark], ctx=context(dark))
    assert np.array_equal(out, via_layer) and out.mean() > 1.5 * dark.mean()
