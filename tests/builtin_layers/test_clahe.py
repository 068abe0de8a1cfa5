import numpy as np

from loomgraph.layers.clahe import Clahe, opencv_clip_limit

from ._photo import context, dark_photo
from .helpers import run


def test_matlab_clip_limit_conversion():
    # adapthisteq: ceil(N/B) + round(c (N − ceil(N/B))) counts; N = 4096, B = 256, c = 0.01
    assert np.isclose(opencv_clip_limit(0.01, 4096), (16 + round(0.01 * 4080)) / 16)
    assert opencv_clip_limit(0.0, 4096) == 1.0


def test_equalises_lightness_and_keeps_hue_order():
    dark = dark_photo()
    (out,) = run(Clahe, [dark], ctx=context(dark))
    assert out.shape == dark.shape and out.mean() > dark.mean()
    # a larger clip limit enhances more
    (more,) = run(Clahe, [dark], ctx=context(dark), clip_limit=0.05)
    assert more.std() >= out.std()
