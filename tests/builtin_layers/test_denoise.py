import numpy as np

from loomgraph.layers.denoise import Denoise

from .helpers import run


def test_isolated_weak_excitation_is_removed_and_strong_block_kept():
    e = np.zeros((4, 5), np.float32)
    e[1:3, 1:3] = 100.0      # a 2x2 block of strong change
    e[0, 4] = 12.0           # an isolated weak cell
    (d,) = run(Denoise, [e])
    # by hand: A at the block cells = 400/9, max A = 400/9, so P = 1/(1 + 0.01·9/400)
    p_block = (400 / 9) / (0.01 + 400 / 9)
    assert np.allclose(d[1:3, 1:3], 100 * p_block, rtol=1e-5)
    assert d[0, 4] == 0.0    # 12 · (12/9) / (400/9) ≈ 0.36 < T_c = 10


def test_threshold_is_inclusive():
    e = np.full((4, 5), 10.0, np.float32)   # interior A = 10 = max A, so D ≈ 10 · 0.999
    (d,) = run(Denoise, [e], t_c=9.99)
    assert d[1, 1] > 0
    (d,) = run(Denoise, [e], t_c=10.0)
    assert d[1, 1] == 0
