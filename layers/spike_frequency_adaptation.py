"""B4 spike-frequency adaptation (Fu et al. 2018)."""

from __future__ import annotations

from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def sfa_kernel(kappa, k_past, k_hat, a, t_sfa, floor):
    rise = kappa[0, 0] - kappa[1, 0]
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
    """

    name = "spike_frequency_adaptation"
    inputs = {"kappa": Port("scalar", "sigmoid membrane potential κ", window=2),
              "k_past": Port("scalar", "K̂(t−1): this node's k_hat through delay: 1")}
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
