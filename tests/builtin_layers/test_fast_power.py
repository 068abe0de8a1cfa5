"""The vectorised power law of R3 (layers/_fast_power.py) against libm's pow."""

import numpy as np
import pytest
from numba import njit

from loomgraph.layers._fast_power import RELATIVE_ERROR, certain, power_row


@njit(cache=True)
def libm_power(values, n, out):
    for x in range(values.shape[0]):
        out[x] = np.float64(values[x]) ** n


@pytest.mark.parametrize("n", [0.01, 0.1, 0.4, 0.5, 0.6, 1.0, 2.5, 4.0])
def test_within_its_stated_error_of_libm_over_the_whole_range(n):
    rng = np.random.default_rng(int(n * 100))
    values = np.concatenate([
        np.exp(rng.uniform(np.log(1.2e-38), np.log(255.0), 200_000)),   # every decade
        rng.uniform(0.0, 255.0, 100_000),                                # grey levels
        np.arange(1, 256), [1.0, 2.0, 0.5, 255.0, 1.1754944e-38]])
    values = values.astype(np.float32)
    values = values[values >= np.float32(1.1754944e-38)]
    fast = np.empty(values.size)
    exact = np.empty(values.size)
    power_row(values.view(np.int32), n, fast, np.empty(values.size, np.int64))
    libm_power(values, n, exact)
    worst = np.max(np.abs(fast / exact - 1.0))
    assert worst < RELATIVE_ERROR / 10          # measured: below 3e-14


def test_certain_only_when_the_whole_interval_rounds_alike():
    one = float(np.float32(1.0))
    half_ulp = 2.0 ** -24                       # the float32 rounding boundary above 1
    assert certain(one, 1e-12, False, True)
    assert not certain(one + half_ulp, 1e-12, False, True)
    assert certain(3.2, 0.1, True, False) and not certain(2.5, 1e-9, True, False)
    assert not certain(0.3, 0.0 + 1e-30, False, False)   # a float64 output keeps every bit
