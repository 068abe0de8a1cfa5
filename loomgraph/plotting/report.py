"""The report's figures, drawn with matplotlib on bare Agg figures (no pyplot state).

Each function returns PNG bytes.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

from .canvas import figure, png

MAX_CURVES = 12          # per panel: more curves stop being readable
MAX_BARS = 40


def _panel_grid(n: int, width: float, height: float):
    """A figure of ``n`` panels (at least one), three to a row, each ``width`` × ``height``
    inches; the unused cells of the last row hidden."""
    n = max(1, n)
    cols = min(3, n)
    rows = math.ceil(n / cols)
    fig = figure(width * cols, height * rows)
    axes = fig.subplots(rows, cols, squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, axes


def nmp_curves(title: str, panels: dict[str, list[dict[str, Any]]],
               thresholds: dict[str, float | None], curve: str = "nmp") -> bytes:
    """One panel per model: the ``curve`` output of each run over frames, alarms marked.

    ``panels`` maps a panel title to rows with ``label``, ``values`` and ``alarm_frame``.
    """
    fig, axes = _panel_grid(len(panels), 4.2, 3.0)
    from matplotlib import colormaps
    for ax, (name, runs) in zip(axes.flat, panels.items()):
        shown = runs[:MAX_CURVES]
        for i, run in enumerate(shown):
            colour = (f"C{i}" if len(shown) <= 10 else
                      colormaps["viridis"](i / max(1, len(shown) - 1)))
            values = [math.nan if v is None else v for v in run["values"]]
            ax.plot(range(len(values)), values, color=colour, lw=1.3, label=run["label"])
            alarm = run.get("alarm_frame")
            if alarm is not None and alarm < len(values):
                ax.plot([alarm], [values[alarm]], marker="v", color=colour, ms=6)
        threshold = thresholds.get(name)
        if threshold is not None and curve == "nmp":
            ax.axhline(threshold, color="0.4", ls="--", lw=0.8, label=f"T_s = {threshold:g}")
        ax.set_title(name + (f" (first {MAX_CURVES} of {len(runs)})" if len(runs) > MAX_CURVES else ""),
                     fontsize=10)
        ax.set_xlabel("frame")
        ax.set_ylabel((curve.upper() if curve == "nmp" else curve) + " (a.u.)")
        if curve == "nmp":
            ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    fig.suptitle(title + "  (▼ alarm frame)", fontsize=11)
    return png(fig)


def ablation_bars(title: str, groups: Sequence[dict[str, Any]], metrics: Sequence[str]) -> bytes:
    """Grouped bars of rate metrics (0..1) per model × point, and the mean alarm frame."""
    groups = list(groups)[:MAX_BARS]
    rates = [m for m in metrics if m in ("d_r", "f_a", "accuracy", "balanced_accuracy")
             and any(g.get(m) is not None for g in groups)]
    alarm = "alarm_frame" in metrics and any(g.get("alarm_frame") is not None for g in groups)
    panels = int(bool(rates)) + int(alarm) or 1
    width = max(5.0, 0.55 * len(groups) * max(1, len(rates)) + 2)
    fig = figure(min(width, 16), 3.2 * panels)
    axes = fig.subplots(panels, 1, squeeze=False)[:, 0]
    labels = [g["label"] for g in groups]
    x = list(range(len(groups)))
    i = 0
    if rates:
        ax = axes[i]
        i += 1
        w = 0.8 / len(rates)
        for k, m in enumerate(rates):
            values = [g.get(m) if g.get(m) is not None else 0 for g in groups]
            bars = ax.bar([v + (k - (len(rates) - 1) / 2) * w for v in x], values, w, label=m.upper()
                          if m in ("d_r", "f_a") else m.replace("_", " "))
            ax.bar_label(bars, labels=[("–" if g.get(m) is None else f"{g[m]:.2f}") for g in groups],
                         fontsize=7)
        ax.set_ylim(0, 1.12)
        ax.set_xticks(x, labels, rotation=30, ha="right", fontsize=8)
        ax.legend(fontsize=8, ncols=len(rates))
        ax.grid(axis="y", alpha=0.3)
    if alarm:
        ax = axes[i]
        values = [g.get("alarm_frame") for g in groups]
        bars = ax.bar(x, [v if v is not None else 0 for v in values], 0.6, color="C3")
        ax.bar_label(bars, labels=["none" if v is None else f"{v:.1f}" for v in values], fontsize=7)
        ax.set_ylabel("mean alarm frame (frame)")
        ax.set_xticks(x, labels, rotation=30, ha="right", fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(title, fontsize=11)
    return png(fig)


def trends(title: str, key: str, panels: dict[str, dict[str, list[tuple[float, float | None]]]]) -> bytes:
    """Metrics against one parameter: one panel per metric, one line per model / dataset.

    Several values at one x (e.g. noise seeds) are drawn as dots and joined by their mean;
    a missing value (None: e.g. no alarm) is left out of the mean.
    """
    fig, axes = _panel_grid(len(panels), 4.6, 3.3)
    for ax, (ylabel, series) in zip(axes.flat, panels.items()):
        for i, (name, pairs) in enumerate(series.items()):
            by_x: dict[float, list[float]] = {}
            for x, y in pairs:
                by_x.setdefault(x, [])
                if y is not None:
                    by_x[x].append(y)
            xs = sorted(by_x)
            means = [sum(by_x[x]) / len(by_x[x]) if by_x[x] else math.nan for x in xs]
            colour = f"C{i % 10}"
            if any(len(v) > 1 for v in by_x.values()):
                ax.scatter([x for x in xs for _ in by_x[x]], [y for x in xs for y in by_x[x]],
                           s=10, color=colour, alpha=0.45)
            ax.plot(xs, means, marker="o", lw=1.3, color=colour, label=name)
        ax.set_xlabel(key)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=11)
    return png(fig)


def tuning_scatter(title: str, points: Sequence[tuple[float | None, float | None, str]],
                   chosen: str | None, objective: str) -> bytes:
    """The objective of every parameter point on the training set against the holdout."""
    fig = figure(5.0, 4.0)
    ax = fig.subplots()
    xs = [p[0] for p in points if p[0] is not None and p[1] is not None]
    ys = [p[1] for p in points if p[0] is not None and p[1] is not None]
    ax.scatter(xs, ys, s=18, color="C0", alpha=0.7, label="parameter points")
    for train, holdout, label in points:
        if label == chosen and train is not None and holdout is not None:
            ax.scatter([train], [holdout], s=80, color="C3", marker="*", label=f"chosen: {label}")
    lo = min(xs + ys + [0.0])
    hi = max(xs + ys + [1.0])
    ax.plot([lo, hi], [lo, hi], color="0.6", lw=0.8, ls="--")
    ax.set_xlabel(f"{objective} on train")
    ax.set_ylabel(f"{objective} on holdout")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=10)
    return png(fig)
