"""Dark adaptation against its floor and its rival, from one ``loomgraph bench`` run.

The floor is one ``cv2.LUT`` pass over the same uint8 image (one read and one write of its
bytes, :func:`loomgraph.benchmarks.clahe.lut_pass`); the rival is OpenCV's CLAHE on the LAB
lightness (:func:`loomgraph.benchmarks.clahe.enhance`).  Both are timed in the same run as
the graph, on the same images (``suite.measure``), so the two ratios compare like with like
on a loaded machine.  Issue 15's targets: at most 2.5 × the LUT pass, at least 3 × faster
than CLAHE.
"""

from __future__ import annotations

MAX_OVER_LUT = 2.5       # the graph's time / one LUT pass, at most
MIN_OVER_CLAHE = 3.0     # CLAHE's time / the graph's, at least


def summary(m) -> str | None:
    """One line: the three times (ms per image) and the two ratios, or None without both
    yardsticks (``m`` is a :class:`loomgraph.benchmarks.suite.Measurement`)."""
    lut, clahe = m.yardsticks.get("lut"), m.yardsticks.get("clahe")
    if lut is None or clahe is None:
        return None
    over_lut, over_clahe = m.ms / (lut * 1e3), clahe * 1e3 / m.ms

    def verdict(ok):
        return "met" if ok else "missed"
    return (f"{m.graph} {m.size[0]}x{m.size[1]}: graph {m.ms:.1f} ms, one cv2.LUT pass "
            f"{lut * 1e3:.1f} ms, CLAHE {clahe * 1e3:.1f} ms per image; graph/LUT "
            f"{over_lut:.2f} (target <= {MAX_OVER_LUT:g}: {verdict(over_lut <= MAX_OVER_LUT)}), "
            f"CLAHE/graph {over_clahe:.2f} (target >= {MIN_OVER_CLAHE:g}: "
            f"{verdict(over_clahe >= MIN_OVER_CLAHE)})")
