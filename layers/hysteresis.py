"""A two-threshold (Schmitt-trigger) gate on a scalar stream."""

from __future__ import annotations

from numba import njit
from pydantic import model_validator

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def hysteresis_kernel(x, previous, state, t, lower, upper):
    v = x[0]
    if t == 0:                       # no history yet: decide by the middle of the band
        state[0] = v >= 0.5 * (lower + upper)
    elif v >= upper:
        state[0] = True
    elif v <= lower:
        state[0] = False
    else:
        state[0] = previous[0]


class Hysteresis(Layer):
    """Hysteresis gate: a flag that turns on at ``x ≥ upper`` and off at ``x ≤ lower``.

    Between the thresholds it keeps its previous value, which the graph feeds
    back through a self-edge ``previous: {from: NODE.state, delay: 1}`` (the
    layer keeps no state of its own), so a signal hovering near one threshold
    does not make the flag flicker.  On the first frame, with no history, the
    flag is ``x ≥ (lower + upper) / 2``.  Generic: the day/night graph gates
    on mean luminance (thesis 7.2, future work).
    """

    name = "hysteresis"
    inputs = {"x": Port("scalar", "the signal"),
              "previous": Port("flag", "this gate's own state one frame ago (self-edge, delay 1)")}
    outputs = {"state": Port("flag", "true once x reached upper, until it falls to lower")}
    uses_frame_index = True

    class Params(LayerParams):
        lower: float = param(20.0, doc="the flag turns off at x <= lower")
        upper: float = param(30.0, doc="the flag turns on at x >= upper")

        @model_validator(mode="after")
        def _ordered(self):
            if not self.lower < self.upper:
                raise ValueError(f"lower ({self.lower:g}) must be below upper ({self.upper:g})")
            return self

    @staticmethod
    def constants(params, context):
        return (float(params.lower), float(params.upper))

    kernel = hysteresis_kernel
