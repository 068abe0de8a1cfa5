"""Excitation centre: where a pooled looming excitation comes from, as a bearing."""

from __future__ import annotations

from numba import njit

from loomgraph import Layer, LayerParams, Port, param

from ._excitation import excess


@njit(cache=True, nogil=True)
def excitation_centre_kernel(cue, bearing_x, bearing_y, floor):
    h, w = cue.shape
    total = 0.0
    sx = 0.0
    sy = 0.0
    for i in range(h):
        for j in range(w):
            e = excess(cue[i, j], floor)     # 0 under the floor: adds nothing
            total += e
            sx += e * (j + 0.5)
            sy += e * (i + 0.5)
    if total > 0.0:
        bearing_x[0] = sx / (total * w)
        bearing_y[0] = sy / (total * h)
    else:
        bearing_x[0] = -1.0
        bearing_y[0] = -1.0


class ExcitationCentre(Layer):
    """Excitation centre (not from the thesis): the bearing of a pooled excitation.

    The LGMD sums its excitation over the whole frame and so says *that* something looms,
    not *where*.  This layer gives the where: the centroid of the excitation above the
    floor, ``x̄ = Σ [cue − floor]+ · (j + ½) / (W · Σ [cue − floor]+)`` and the same for
    ``ȳ`` with the rows, as fractions of the frame's width and height — the cells that
    ``looming_membrane`` pools (use the same ``floor``), weighted as it weights them.
    Both are −1 when no cell is excited.  A warning read out of the membrane then points at
    what set it off, so a user can tell a warning on the colliding car from one on a lamp.
    """

    name = "excitation_centre"
    inputs = {"cue": Port("frame", "looming cue, 1/s (what looming_membrane pools)")}
    outputs = {"bearing_x": Port("scalar", "centre of the excitation, fraction of the width "
                                           "(−1: none)"),
               "bearing_y": Port("scalar", "centre of the excitation, fraction of the height "
                                           "(−1: none)")}

    class Params(LayerParams):
        floor: float = param(0.6, ge=0, unit="1/s",
                             doc="cue below this is not excitation (looming_membrane's floor)")

    @staticmethod
    def constants(params, context):
        return (float(params.floor),)

    kernel = excitation_centre_kernel
