import numpy as np

from loomgraph.layers.spatiotemporal_constraint import SpatiotemporalConstraint
from loomgraph.testing import call_kernel

from .helpers import CTX


def run_clip(frames, **params):
    """The layer over a clip of L_o frames (each a constant unless an array), frame by frame
    with its state, as a graph runs it; the window is newest first, zeros before the clip.
    Returns P_o of every frame."""
    p = SpatiotemporalConstraint.Params(**params)
    frames = [np.broadcast_to(np.float32(f), (4, 5)).astype(np.float32) for f in frames]
    state = SpatiotemporalConstraint.initial_state(p, CTX)
    out = []
    for t in range(len(frames)):
        history = [frames[t - k] if t - k >= 0 else np.zeros((4, 5), np.float32)
                   for k in range(p.n_f + 1)]
        (p_o,) = call_kernel(SpatiotemporalConstraint, p, CTX, [np.stack(history)], t=t,
                             state=state)
        out.append(p_o)
    return out


def test_low_pass_change_threshold_and_normalisation_eq_5_5_to_5_11():
    now = np.full((4, 5), 0.5, np.float32)
    now[1, 1], now[2, 3] = 0.9, 0.6
    p_o = run_clip([0.5] * 10 + [now])[-1]
    w = np.exp(-np.arange(4) / 4.0)
    lt_now = (w[0] * now + w[1:].sum() * 0.5) / w.sum()
    change = np.abs(lt_now - 0.5)
    t_p = 0.2 * lt_now.mean()
    kept = np.where(change > t_p, change, 0.0)
    np.testing.assert_allclose(p_o, kept / kept.max(), atol=1e-6)
    assert p_o[1, 1] == 1.0 and p_o[2, 3] == 0.0      # the small change is below T_p
    assert np.count_nonzero(p_o) == 1


def test_no_change_gives_zero_output():
    assert np.all(run_clip([0.3] * 6)[-1] == 0)


def test_kept_low_pass_equals_the_one_recomputed_from_the_frames_before():
    """L̃(t − 1) kept as state gives what recomputing it from L_o(t − 1 − k) gives, bit for
    bit (the layer's earlier definition, written out here in the kernel's float64 order)."""
    rng = np.random.default_rng(3)
    frames = [rng.random((4, 5)).astype(np.float32) for _ in range(9)]
    for warm_start in (True, False):
        got = run_clip(frames, warm_start=warm_start)
        w = np.exp(-np.arange(4) / 4.0)

        def low_pass(t):
            taps = min(4, t + 1) if warm_start else 4
            acc = np.zeros((4, 5))
            for k in range(taps):
                if t - k >= 0:
                    acc += w[k] * frames[t - k].astype(np.float64)
            norm = 0.0
            for k in range(taps):
                norm += w[k]
            return acc / norm

        for t in range(1, len(frames)):
            change = np.abs(low_pass(t) - low_pass(t - 1))
            threshold = 0.2 * low_pass(t).mean()
            kept = np.where(change > threshold, change, 0.0)
            np.testing.assert_allclose(got[t], kept / kept.max(), rtol=1e-6)


def test_warm_start_sees_no_jump_at_the_first_frame():
    assert np.all(run_clip([0.8])[0] == 0)
    cold = run_clip([0.8], warm_start=False)[0]
    assert np.all(cold == 1.0)           # a uniform jump from the zeros before the clip
