"""Fu's spike count and collision alarm (Fu et al. 2018)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def fu_alarm_kernel(k_hat, inhibit, spikes, spike, count, alarm, total, gain, offset, n_alarm):
    n = math.floor(math.exp(gain * (k_hat[0] - offset)))
    if inhibit[0]:
        n = 0
    spikes[0] = n
    spike[0] = n > 0
    if n > 0:
        total[0] += n
    else:
        total[0] = 0.0
    count[0] = total[0]
    alarm[0] = total[0] >= n_alarm


class FuAlarm(Layer):
    """Fu's spike count and collision alarm (Fu et al. 2018; MODELS.md B4, B6).

    Spikes per frame ``n = floor(exp(4 · (K̂ − 0.78)))`` (0 when feed-forward
    inhibition is on this frame); the count accumulates over frames that spike
    and is reset by a frame without a spike; the alarm is on while the count is
    at least 5.
    """

    name = "fu_alarm"
    inputs = {"k_hat": Port("scalar", "adapted potential K̂ (spike_frequency_adaptation)"),
              "inhibit": Port("flag", "feed-forward inhibition (optional)", optional=True)}
    outputs = {"spikes": Port("scalar", "spikes this frame"),
               "spike": Port("flag", "at least one spike this frame"),
               "count": Port("scalar", "accumulated spike count"),
               "alarm": Port("flag", "collision alarm")}
    state = ("total",)

    class Params(LayerParams):
        gain: float = param(4.0, gt=0, doc="gain of the spike mapping exp(gain · (K̂ − offset))")
        offset: float = param(0.78, doc="offset of the spike mapping")
        n_alarm: float = param(5.0, gt=0, unit="spikes", doc="accumulated spikes that raise the alarm")

    @classmethod
    def initial_state(cls, params, context):
        return {"total": np.zeros(1, dtype=np.float64)}

    @staticmethod
    def constants(params, context):
        return (float(params.gain), float(params.offset), float(params.n_alarm))

    kernel = fu_alarm_kernel
