import numpy as np

from loomgraph.layers.lime import Lime, lime_enhance

from ._photo import context, dark_photo
from .helpers import run


def test_refined_illumination_is_a_smooth_version_of_max_rgb():
    dark = dark_photo()
    out, t = lime_enhance(dark, lam=0.15, sigma=2.0, gamma=1.0, strategy="gaussian", eps=1e-3)
    t_hat = dark.max(axis=2) / 255.0
    assert abs(t.mean() - t_hat.mean()) < 0.05          # the data term keeps T near T̂
    # smoother: a smaller total variation than T̂
    tv = lambda a: np.abs(np.diff(a, axis=0)).sum() + np.abs(np.diff(a, axis=1)).sum()
    assert tv(t) < tv(t_hat)


def test_retinex_division_brightens():
    dark = dark_photo()
    (out,) = run(Lime, [dark], ctx=context(dark))
    assert out.mean() > 2 * dark.mean() and out.max() <= 255
    (weaker,) = run(Lime, [dark], ctx=context(dark), gamma=0.5)
    assert weaker.mean() < out.mean()                  # γ < 1 lifts T, so less gain
