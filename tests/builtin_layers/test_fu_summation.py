import numpy as np

from loomgraph.layers.fu_summation import FuSummation

from .helpers import run


def test_on_channel_and_threshold():
    on = np.zeros((4, 5), np.float32)
    on[1:3, 1:4] = 100.0
    zero = np.zeros((4, 5), np.float32)
    s, g = run(FuSummation, [on, zero, zero, zero])
    # no past ON and no OFF: S = ON where ON ≥ 30; G = S ⊛ MEAN9
    assert np.allclose(s, on)
    assert np.isclose(g[2, 2], 600 / 9)


def test_off_channel_spread_minus_its_past():
    off = np.full((4, 5), 40.0, np.float32)
    zero = np.zeros((4, 5), np.float32)
    s, _ = run(FuSummation, [zero, zero, off, np.full((4, 5), 10.0, np.float32)])
    # interior cells: W8 sums to 1.5, so S_off = 60 − 10
    assert np.isclose(s[1, 1], 50.0)
    s, _ = run(FuSummation, [zero, zero, off, np.full((4, 5), 40.0, np.float32)])
    assert s[1, 1] == 0.0                                 # 20 < 30: dropped


def test_lowpass_taps_mix_the_current_and_past_frame_like_fus_code():
    """taps: lowpass (LGMDs.cs Convolve_ST): the ON inhibition spreads a·ON(t) + (1−a)·ON(t−1),
    a = Δt/(Δt+30 ms) on the nearest neighbours and Δt/(Δt+60 ms) on the diagonals."""
    on = np.full((4, 5), 100.0, np.float32)
    past = np.full((4, 5), 20.0, np.float32)
    zero = np.zeros((4, 5), np.float32)
    dt = 1000 / 30
    near, diag = dt / (dt + 30), dt / (dt + 60)
    mix = 4 * 0.25 * (near * 100 + (1 - near) * 20) + 4 * 0.125 * (diag * 100 + (1 - diag) * 20)
    s, _ = run(FuSummation, [on, past, zero, zero], taps="lowpass", w_on=0.5, threshold=-1e9)
    assert np.isclose(s[1, 1], 100 - 0.5 * mix, rtol=1e-6)
    s_delay, _ = run(FuSummation, [on, past, zero, zero], w_on=0.5, threshold=-1e9)
    assert np.isclose(s_delay[1, 1], 100 - 0.5 * 1.5 * 20)


def test_off_inhibition_current_uses_this_frames_off():
    off = np.full((4, 5), 40.0, np.float32)
    past = np.full((4, 5), 10.0, np.float32)
    zero = np.zeros((4, 5), np.float32)
    s, _ = run(FuSummation, [zero, zero, off, past], off_inhibition="current", threshold=-1e9)
    assert np.isclose(s[1, 1], 1.5 * 40 - 40)             # OFF(t) ⊛ W8 − OFF(t)
