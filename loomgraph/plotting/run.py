"""A picture of a run: the scalar outputs over frame number.

The plot is drawn on a bare :class:`matplotlib.figure.Figure` with the Agg
canvas, so it never touches pyplot's global state or the user's configured
backend and works without a display.
"""

from __future__ import annotations

import io

import numpy as np

from loomgraph.result import Result

# Outputs drawn as events rather than as lines.
_EVENT_OUTPUTS = ("spike", "alarm")


def plot_result(result: Result) -> bytes:
    """Draw the scalar outputs of ``result`` and return the figure as PNG bytes.

    The main panel shows the ``nmp`` output (or, if there is none, the first
    scalar output) as a line over frame number, a dashed horizontal line at
    ``result.thresholds`` for that output labelled "spiking threshold" when
    one is given, the frames where ``spike`` is true as tick marks along the
    top, and a vertical line at ``result.alarm_frame`` labelled "alarm" when it
    is not None.  Any other scalar outputs (except the ``spike`` and ``alarm``
    flags) are drawn as lines in a second panel below.  The title is the graph
    name and the input.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.transforms import blended_transform_factory

    scalars = result.scalar_outputs()
    primary = "nmp" if "nmp" in scalars else next(
        (k for k in scalars if k not in _EVENT_OUTPUTS), next(iter(scalars), None))
    others = [k for k in scalars if k != primary and k not in _EVENT_OUTPUTS]

    fig = Figure(figsize=(9, 6.5 if others else 4.5), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    if others:
        ax, ax_other = fig.subplots(2, 1, sharex=True, height_ratios=(2, 1))
    else:
        ax, ax_other = fig.subplots(1, 1), None

    title = result.graph if not result.source else f"{result.graph} — {result.source}"
    ax.set_title(title, fontsize=10)

    if primary is None:
        ax.text(0.5, 0.5, "no scalar outputs", ha="center", va="center", transform=ax.transAxes)
    else:
        values = _as_float(scalars[primary])
        ax.plot(np.arange(values.size), values, color="tab:blue", lw=1.2, label=primary)
        ax.set_ylabel(primary)
        threshold = result.thresholds.get(primary)
        if threshold is not None and np.isfinite(threshold):
            ax.axhline(float(threshold), color="tab:red", ls="--", lw=1, label="spiking threshold")

    spike = scalars.get("spike")
    if spike is not None and primary != "spike":
        frames = np.flatnonzero(_as_float(spike) > 0)
        if frames.size:
            top = blended_transform_factory(ax.transData, ax.transAxes)
            ax.vlines(frames, 0.93, 1.0, transform=top, color="black", lw=1, label="spikes")

    if result.alarm_frame is not None:
        ax.axvline(result.alarm_frame, color="tab:orange", lw=1.5, label="alarm")

    for name in others:
        values = _as_float(scalars[name])
        ax_other.plot(np.arange(values.size), values, lw=1, label=name)
    if ax_other is not None:
        ax_other.legend(loc="upper left", fontsize=8)
        ax_other.set_xlabel("frame")
    else:
        ax.set_xlabel("frame")

    if primary is not None:
        ax.legend(loc="upper left", fontsize=8)
    ax.set_xlim(0, max(result.frames - 1, 1))
    if result.fps and result.fps > 0:
        fps = float(result.fps)
        secondary = ax.secondary_xaxis("top", functions=(lambda f: f / fps, lambda t: t * fps))
        secondary.set_xlabel("time (s)", fontsize=8)
        secondary.tick_params(labelsize=8)

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()


def _as_float(values: np.ndarray) -> np.ndarray:
    """A 1-D float view of an output for plotting (flags become 0/1)."""
    return np.asarray(values, dtype=np.float64).reshape(-1)
