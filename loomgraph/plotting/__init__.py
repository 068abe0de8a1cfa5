"""Every figure loomgraph draws, off-screen with matplotlib's Agg canvas (never pyplot).

* :mod:`.canvas` — a bare figure, PNG bytes, the thesis' caption beside a measured figure;
* :mod:`.run` — ``nmp.png``: a run's scalar outputs over time (or, for a graph without
  scalar outputs, a montage of its frame outputs);
* :mod:`.probes` — recorded probes as PNG strips (Fig. 3.8), MP4 or GIF;
* :mod:`.report` — the figures of the sweep report;
* :mod:`.graph` — a picture of a graph: nodes in schedule order, ports, delay edges.

Each axis is labelled with its unit, and scalars of different scales get axes of their own.
"""

from .canvas import figure, png, thesis_note

__all__ = ["figure", "png", "thesis_note"]
