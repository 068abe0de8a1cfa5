import numpy as np
import pytest

from loomgraph.layers.looming_cue import LoomingCue

from ._stepper import Stepper

H, W = 48, 64
Y, X = np.mgrid[0:H, 0:W].astype(np.float32)


def cue(u, v, weight=None, **params):
    step = Stepper(LoomingCue, size=(H, W), **params)
    weight = np.ones((H, W), np.float32) if weight is None else weight
    c, e = step(u.astype(np.float32), v.astype(np.float32), weight)
    return c, e


def test_expansion_about_its_own_centre_is_a_looming_cue():
    rate = 0.02                                  # per frame: τ = 50 frames = 1.67 s at 30 fps
    c, e = cue(rate * (X - W / 2), rate * (Y - H / 2))
    assert e[H // 2, W // 2] == pytest.approx(30 * rate, rel=0.1)
    assert c[H // 2, W // 2] > 0.5 * 30 * rate
    # far from the focus of expansion the flow is fast: the bearing term wins
    assert c[2, 2] < c[H // 2, W // 2]


def test_translation_and_contraction_give_no_cue():
    c, _ = cue(np.full((H, W), 1.0), np.zeros((H, W)))
    assert c.max() <= 0.0
    c, _ = cue(-0.02 * (X - W / 2), -0.02 * (Y - H / 2))
    assert c.max() <= 0.0


def test_without_the_bearing_term_cue_is_the_expansion():
    rate = 0.02
    c, e = cue(rate * (X - W / 2) + 1.0, rate * (Y - H / 2), bearing=0)
    assert np.allclose(c, e)


def test_flow_without_texture_is_ignored():
    rate = 0.05
    c, e = cue(rate * (X - W / 2), rate * (Y - H / 2), weight=np.zeros((H, W), np.float32))
    assert not c.any() and not e.any()
