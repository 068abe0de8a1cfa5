"""The shape of a finished task's record (``results/<id>.json``), checked when it is read.

A result file can be damaged in ways JSON parsing does not see: a metric edited or written
as text, a list where a number belongs, curves that are not lists of numbers. ``report`` and
the tables would then fail deep inside ``statistics.mean`` with a ``TypeError``. The storage
reads every record through :func:`problem`, and a record with a problem is quarantined and
recomputed like one cut short (docs/reliability.md).

The schema names the metrics :func:`loomgraph.sweep.metrics.run_metrics` writes; a metric it
does not name (a later version's, a plugin's) must still be a number, a bool, a string or
null, so the tables can hold it.
"""

from __future__ import annotations

from typing import Any, Literal, Optional, Union

from pydantic import BaseModel, ConfigDict, StrictBool, StrictFloat, StrictInt, StrictStr, \
    ValidationError

Number = Union[StrictInt, StrictFloat]          # JSON numbers; strings and bools refused
Verdict = Literal["TP", "FN", "premature", "late", "FP", "TN"]


class RunMetrics(BaseModel):
    """Per-run numbers (MODELS.md §7), as :func:`run_metrics` records them."""
    model_config = ConfigDict(extra="allow", strict=True)

    frames: StrictInt
    fps: Number
    alarm_frame: Optional[StrictInt] = None
    verdict: Optional[Verdict] = None
    hit: Optional[StrictBool] = None
    nmp_max: Optional[Number] = None
    nmp_peak_frame: Optional[StrictInt] = None
    elapsed_s: Optional[Number] = None
    ms_per_frame: Optional[Number] = None
    loe: Optional[Number] = None
    loe_frames: Optional[list[StrictInt]] = None
    f_measure: Optional[Number] = None
    n_cues: Optional[Number] = None
    precision: Optional[Number] = None
    recall: Optional[Number] = None


class FinishedTask(BaseModel):
    """The parts of a finished task's record that the tables and the report read."""
    model_config = ConfigDict(extra="allow", strict=True)

    id: StrictStr
    status: Literal["ok"]
    metrics: RunMetrics
    curves: dict[str, list[Optional[Number]]] = {}
    probes: dict[str, Any] = {}


_SCALAR = (int, float, str, bool, type(None))
_NUMBER_TAGS = ("int", "float")   # how pydantic names the members of Number in an error


def problem(record: dict[str, Any]) -> str | None:
    """Why ``record`` is not a sound finished task, or None if it is."""
    try:
        checked = FinishedTask.model_validate(record)
    except ValidationError as exc:
        first = exc.errors()[0]
        loc = [str(part) for part in first["loc"]]
        msg = first["msg"]
        if loc and loc[-1] in _NUMBER_TAGS:      # a Number union: name the kind, not a member
            loc, msg = [part for part in loc if part not in _NUMBER_TAGS], "should be a number"
        return f"{'.'.join(loc)}: {msg} (got {_short(first.get('input'))})"
    for key, value in (checked.metrics.model_extra or {}).items():
        if not isinstance(value, _SCALAR):
            return f"metrics.{key}: a metric must be a number, bool, string or null " \
                   f"(got {_short(value)})"
    return None


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."
