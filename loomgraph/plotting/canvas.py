"""Matplotlib figures drawn off-screen, shared by plots, reports and reproductions.

Figures are made with the Agg canvas directly (never ``pyplot``), so drawing
one never changes the user's matplotlib backend or global state.
"""

from __future__ import annotations

import io


def figure(width: float, height: float):
    """A new constrained-layout figure of ``width`` × ``height`` inches at 100 dpi."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(width, height), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def png(fig) -> bytes:
    """The figure as PNG bytes."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()


def thesis_note(fig, text: str) -> None:
    """Print the thesis' figure (its reported finding) beside the measured one."""
    fig.supxlabel("Thesis: " + text, fontsize=8, color="0.25", wrap=True)
