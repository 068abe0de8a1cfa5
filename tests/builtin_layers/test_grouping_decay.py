import numpy as np

from loomgraph.layers.grouping_decay import GroupingDecay

from .helpers import run


def test_coherent_patch_kept_isolated_cell_decays():
    s = np.zeros((4, 5), np.float32)
    s[0:2, 0:3] = 40.0          # a coherent patch
    s[3, 4] = 40.0              # an isolated cell
    (g,) = run(GroupingDecay, [s])
    ce = np.zeros((6, 7), np.float32)
    ce[1:5, 1:6] = s
    ce = sum(ce[1 + i:5 + i, 1 + j:6 + j] for i in (-1, 0, 1) for j in (-1, 0, 1)) / 9
    omega = 0.01 + np.abs(ce).max() / 4
    expected = s * ce / omega
    expected[expected * 0.5 < 15] = 0
    assert np.allclose(g, expected, rtol=1e-5)
    assert g[0, 1] > 0 and g[3, 4] == 0
