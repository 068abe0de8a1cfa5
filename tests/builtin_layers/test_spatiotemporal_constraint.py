import numpy as np

from loomgraph.layers.spatiotemporal_constraint import SpatiotemporalConstraint

from .helpers import run


def window(values):
    """(n_f + 2, 4, 5) stack, newest first, each frame a constant unless given as an array."""
    return np.stack([np.broadcast_to(np.float32(v), (4, 5)) for v in values]).astype(np.float32)


def test_low_pass_change_threshold_and_normalisation_eq_5_5_to_5_11():
    now = np.full((4, 5), 0.5, np.float32)
    now[1, 1], now[2, 3] = 0.9, 0.6
    lo = window([now, 0.5, 0.5, 0.5, 0.5])
    (p_o,) = run(SpatiotemporalConstraint, [lo], t=10)
    w = np.exp(-np.arange(4) / 4.0)
    lt_now = (w[0] * now + w[1:].sum() * 0.5) / w.sum()
    change = np.abs(lt_now - 0.5)
    t_p = 0.2 * lt_now.mean()
    kept = np.where(change > t_p, change, 0.0)
    np.testing.assert_allclose(p_o, kept / kept.max(), atol=1e-6)
    assert p_o[1, 1] == 1.0 and p_o[2, 3] == 0.0      # the small change is below T_p
    assert np.count_nonzero(p_o) == 1


def test_no_change_gives_zero_output():
    (p_o,) = run(SpatiotemporalConstraint, [window([0.3] * 5)], t=10)
    assert np.all(p_o == 0)


def test_warm_start_sees_no_jump_at_the_first_frame():
    lo = window([0.8, 0, 0, 0, 0])
    (p_o,) = run(SpatiotemporalConstraint, [lo], t=0)
    assert np.all(p_o == 0)
    (cold,) = run(SpatiotemporalConstraint, [lo], t=0, warm_start=False)
    assert np.all(cold == 1.0)           # a uniform jump from the zeros before the clip
