"""Mean of a frame, as a scalar stream (e.g. the mean luminance of a scene)."""

from __future__ import annotations

from numba import njit

from loomgraph import Layer, Port


@njit(cache=True, nogil=True)
def frame_mean_kernel(x, mean):
    total = 0.0
    h, w = x.shape
    for y in range(h):
        for c in range(w):
            total += x[y, c]
    mean[0] = total / (h * w)


class FrameMean(Layer):
    """Mean of a frame: ``mean(t) = Σ X(t) / n_cell``.

    A generic reduction; the day/night graph feeds it the luminance to drive a
    ``hysteresis`` gate (thesis 7.2, future work).
    """

    name = "frame_mean"
    inputs = {"x": Port("frame", "any frame")}
    outputs = {"mean": Port("scalar", "mean over all pixels")}

    kernel = frame_mean_kernel
