import numpy as np

from loomgraph.layers.fu_alarm import FuAlarm

from .helpers import CTX


def step(state, k_hat, inhibit=False):
    from loomgraph.testing import call_kernel
    p = FuAlarm.Params()
    return call_kernel(FuAlarm, p, CTX, [np.array([k_hat]), np.array([inhibit])], state=state)


def test_spikes_accumulate_and_reset():
    state = FuAlarm.initial_state(FuAlarm.Params(), CTX)
    n = int(np.floor(np.exp(4 * (1.0 - 0.78))))          # 2 spikes per frame at K̂ = 1
    spikes, spike, count, alarm = step(state, 1.0)
    assert spikes[0] == n and spike[0] and count[0] == n and not alarm[0]
    step(state, 1.0)
    spikes, spike, count, alarm = step(state, 1.0)
    assert count[0] == 3 * n and alarm[0]                # ≥ 5 accumulated
    spikes, spike, count, alarm = step(state, 0.5)       # no spike: the count resets
    assert spikes[0] == 0 and count[0] == 0 and not alarm[0]


def test_feed_forward_inhibition_silences():
    state = FuAlarm.initial_state(FuAlarm.Params(), CTX)
    spikes, spike, count, alarm = step(state, 1.0, inhibit=True)
    assert spikes[0] == 0 and not spike[0]
