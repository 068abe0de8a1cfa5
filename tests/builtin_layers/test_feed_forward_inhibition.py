import numpy as np
import pytest

from loomgraph.layers.feed_forward_inhibition import FeedForwardInhibition as FFI

from .helpers import run


def test_mean_absolute_change_eq_3_26_to_3_28():
    p = np.full((4, 5), -12.0, np.float32)
    unconnected = np.zeros(1)                  # ffi_past left unconnected: the engine gives 0
    ffi, inhibit = run(FFI, [p, unconnected])
    assert ffi[0] == pytest.approx(12.0) and inhibit[0]
    ffi, inhibit = run(FFI, [p, unconnected], enabled=False)
    assert not inhibit[0]
    ffi, inhibit = run(FFI, [p / 2, unconnected])
    assert not inhibit[0]


def test_lowpass_and_inclusive_threshold_of_fus_code():
    """tau > 0 smooths the mean with FFI(t−1) (LGMDs.cs, τ = 90 ms); inclusive compares ≥."""
    p = np.full((4, 5), 12.0, np.float32)
    share = (1000 / 30) / (1000 / 30 + 90)
    ffi, inhibit = run(FFI, [p, np.array([4.0])], tau=90)
    assert ffi[0] == pytest.approx(share * 12 + (1 - share) * 4)
    assert not inhibit[0]                                  # 6.16 < 10
    ffi, inhibit = run(FFI, [np.full((4, 5), 10.0, np.float32), np.zeros(1)])
    assert not inhibit[0]
    ffi, inhibit = run(FFI, [np.full((4, 5), 10.0, np.float32), np.zeros(1)], inclusive=True)
    assert inhibit[0]
