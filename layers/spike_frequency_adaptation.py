"""B4 spike-frequency adaptation (Fu et al. 2018)."""

from __future__ import annotations

from numba import njit

from loomgraph import Layer, LayerParams, Port, param


#: κ of a vetoed frame in Fu's code: the sigmoid of MP = 0 (LGMDs.cs sets SMP = 0.5)
VETOED_KAPPA = 0.5


@njit(cache=True, nogil=True)
def sfa_kernel(kappa, k_past, veto, k_hat, a, t_sfa, floor):
    if veto[0]:                  # a vetoed frame: K̂ = the floor, as in LGMDs.cs
        k_hat[0] = floor
        return
    previous = VETOED_KAPPA if veto[1] else kappa[1, 0]
    rise = kappa[0, 0] - previous
    if rise <= t_sfa:
        v = a * (k_past[0] + rise)
    else:
        v = a * kappa[0, 0]
    k_hat[0] = v if v > floor else floor


class SpikeFrequencyAdaptation(Layer):
    """B4 spike-frequency adaptation (Fu et al. 2018; MODELS.md B4).

    With ``a = τ / (τ + Δt)``, ``τ = 800 ms``, ``T_sfa = 0.003``: if
    ``κ(t) − κ(t−1) ≤ T_sfa`` then ``K̂(t) = a · (K̂(t−1) + κ(t) − κ(t−1))``, else
    ``K̂(t) = a · κ(t)``; ``K̂`` is floored at 0.5.  ``K̂(t−1)`` comes through a
    recurrent edge: connect ``k_past`` to this node's ``k_hat`` with ``delay: 1``.
    The spikes per frame, ``floor(exp(4 · (K̂ − 0.78)))``, are counted by
    ``fu_alarm``.

    ``veto`` (optional, left unconnected in MODELS.md's TCM2) is the reading of Fu's
    LGMDs.cs: on a frame that feed-forward inhibition vetoes, K̂ is the floor, and the
    next frame's rise is taken from κ = 0.5 (the code sets the membrane to 0 on that
    frame).  Connect it to the FFI node's ``inhibit``.
    """

    name = "spike_frequency_adaptation"
    inputs = {"kappa": Port("scalar", "sigmoid membrane potential κ", window=2),
              "k_past": Port("scalar", "K̂(t−1): this node's k_hat through delay: 1"),
              "veto": Port("flag", "feed-forward inhibition of this frame (Fu's code reading)",
                           window=2, optional=True)}
    outputs = {"k_hat": Port("scalar", "adapted potential K̂")}

    class Params(LayerParams):
        tau: float = param(800.0, gt=0, unit="ms", doc="adaptation time constant τ")
        t_sfa: float = param(0.003, doc="T_sfa: rises of κ up to this adapt")
        floor: float = param(0.5, doc="lower bound of K̂")

    @staticmethod
    def constants(params, context):
        a = params.tau / (params.tau + context.dt_ms)
        return (float(a), float(params.t_sfa), float(params.floor))

    kernel = sfa_kernel
