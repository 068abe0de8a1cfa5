"""Looming membrane: pooled looming cue, a leaky membrane and the time to contact."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from loomgraph import Layer, LayerParams, Port, param

from ._excitation import excess


@njit(cache=True, nogil=True)
def looming_membrane_kernel(cue, expansion, repeat, mp, ttc, drive, potential, floor, decay):
    h, w = cue.shape
    total = 0.0
    rate = 0.0
    for i in range(h):
        for j in range(w):
            e = excess(cue[i, j], floor)     # 0 under the floor: adds nothing
            total += e
            rate += e * expansion[i, j]
    if not repeat[0]:
        potential[0] = decay * potential[0] + (1.0 - decay) * total
        drive[0] = rate / total if total > 0.0 else 0.0
    mp[0] = potential[0]
    ttc[0] = 1.0 / drive[0] if drive[0] > 0.0 else np.inf


class LoomingMembrane(Layer):
    """Looming membrane (not from the thesis; for real dashcam video): ``MP`` and the time to contact.

    The excitation is the looming cue above a floor, summed over the frame,
    ``S(t) = Σ_xy [cue − floor]+`` (1/s · px), so a large object coming fast excites many
    cells strongly; ``floor`` (1/s) ignores expansion slower than 1/floor s to contact.  The
    membrane is leaky, like the LGMD's: ``MP(t) = k · MP(t−1) + (1 − k) · S(t)``,
    ``k = exp(−Δt / membrane_tau)``, updated on new frames only.  ``ttc`` is the time to
    contact, ``1 / ē`` s, with ē the expansion rate averaged over the excited cells
    (weighted by their excess); +inf when nothing is excited.  Feed ``mp`` to ``nmp``
    (B3, ``NMP = 1 − exp(−MP / (β · n_cell))``), ``spiking`` and ``alarm``.
    """

    name = "looming_membrane"
    inputs = {"cue": Port("frame", "looming cue, 1/s"),
              "expansion": Port("frame", "expansion rate 1/τ, 1/s"),
              "repeat": Port("flag", "true on a repeated frame (no update)", optional=True)}
    outputs = {"mp": Port("scalar", "membrane potential, 1/s · px"),
               "ttc": Port("scalar", "estimated time to contact, s (+inf: none)",
                                   unit="s")}
    state = ("drive", "potential")

    class Params(LayerParams):
        floor: float = param(0.6, ge=0, unit="1/s", choice=True,
                             doc="cue below this is ignored (1/floor s to contact) "
                                 "[choice: 0.6]")
        membrane_tau: float = param(0.1, ge=0, le=60, unit="s", choice=True,
                                    doc="membrane time constant (0: no leak) [choice: 0.1 s]")

    @classmethod
    def initial_state(cls, params, context):
        return {"drive": np.zeros(1), "potential": np.zeros(1)}

    @staticmethod
    def constants(params, context):
        tau = params.membrane_tau
        decay = math.exp(-1.0 / (tau * context.fps)) if tau > 0 else 0.0
        return (float(params.floor), decay)

    kernel = looming_membrane_kernel
