import numpy as np
import pytest

from loomgraph.layers.feed_forward_inhibition import FeedForwardInhibition as FFI

from .helpers import run


def test_mean_absolute_change_eq_3_26_to_3_28():
    p = np.full((4, 5), -12.0, np.float32)
    ffi, inhibit = run(FFI, [p])
    assert ffi[0] == pytest.approx(12.0) and inhibit[0]
    ffi, inhibit = run(FFI, [p], enabled=False)
    assert not inhibit[0]
    ffi, inhibit = run(FFI, [p / 2])
    assert not inhibit[0]
