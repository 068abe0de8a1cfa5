"""Metrics of the thesis (MODELS.md §7), one module per family.

* :mod:`.detection` — detection success rate D_R, false-alarm rate F_A,
  accuracy (thesis 3.29, 3.30, 3.32) and balanced accuracy.
"""

from .detection import DetectionSummary, accuracy, detection_rates, summarize

__all__ = ["DetectionSummary", "accuracy", "detection_rates", "summarize"]
