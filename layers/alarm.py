"""B6 collision alarm (thesis eq. 3.25)."""

from __future__ import annotations

from numba import njit
from pydantic import model_validator

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def alarm_kernel(spikes, alarm, n_sp):
    count = 0
    for k in range(spikes.shape[0]):
        if spikes[k, 0]:
            count += 1
    alarm[0] = count >= n_sp


class Alarm(Layer):
    """B6 collision alarm (thesis eq. 3.25).

    The alarm is on in every frame where at least ``n_sp`` of the last ``n_ts``
    frames spiked; the first such frame is the alarm frame A_F.  The thesis'
    "n_sp = 4 successive spikes" is ``n_sp = n_ts = 4``; Yue & Rind use 4 of 5.
    """

    name = "alarm"
    inputs = {"spike": Port("flag", "spikes", window="n_ts")}
    outputs = {"alarm": Port("flag", "collision alarm")}

    class Params(LayerParams):
        n_sp: int = param(4, ge=1, le=1000, doc="spikes needed within the window")
        n_ts: int = param(4, ge=1, le=1000, unit="frames", doc="window length in frames")

        @model_validator(mode="after")
        def _window_holds_spikes(self):
            if self.n_sp > self.n_ts:
                raise ValueError(f"n_sp ({self.n_sp}) cannot exceed n_ts ({self.n_ts})")
            return self

    @staticmethod
    def constants(params, context):
        return (int(params.n_sp),)

    kernel = alarm_kernel
