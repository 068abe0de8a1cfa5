"""B3 normalised membrane potential (thesis eq. 3.23, 6.23; Yue & Rind's sigmoid)."""

from __future__ import annotations

import math
from typing import Literal

from numba import njit

from loomgraph import Layer, LayerParams, Port, param


@njit(cache=True, nogil=True)
def nmp_kernel(mp, nmp, sigmoid, scale):
    if sigmoid:
        nmp[0] = 1.0 / (1.0 + math.exp(-mp[0] / scale))
    else:
        nmp[0] = 1.0 - math.exp(-mp[0] / scale)


class NormalisedMembranePotential(Layer):
    """B3 normalised membrane potential (thesis eq. 3.23, 6.23).

    Exponential (3.23): ``NMP = 1 − exp(−MP / (β · n_cell))``, ``β = 0.25``.
    Sigmoid (Yue & Rind 2006, Fu 2018): ``κ = 1 / (1 + exp(−MP / (n_cell · C_sig)))``.
    ``n_cell = H · W`` comes from the bound frame size.
    """

    name = "nmp"
    inputs = {"mp": Port("scalar", "membrane potential MP")}
    outputs = {"nmp": Port("scalar", "normalised membrane potential")}

    class Params(LayerParams):
        activation: Literal["exponential", "sigmoid"] = param("exponential", doc="3.23 or sigmoid")
        beta: float = param(0.25, gt=0, doc="β of the exponential activation (angular threshold)")
        c_sig: float = param(1.0, gt=0, doc="C_sig of the sigmoid activation")

    @staticmethod
    def constants(params, context):
        sigmoid = params.activation == "sigmoid"
        coeff = params.c_sig if sigmoid else params.beta
        return (sigmoid, float(coeff * context.n_cell))

    kernel = nmp_kernel
