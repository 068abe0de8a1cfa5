"""The real dashcam crash clips (``../shared/data/crash``) and their scoring rule.

The folder's README: a collision clip (``c*``) is detected when the model's
first alarm falls in the second half of the clip; an earlier first alarm is
premature and counts as a miss; any alarm on a no-collision clip (``nc*``) is
a false alarm.  ``labels.csv`` gives ``clip,collision,light,notes``.
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass
from pathlib import Path

from .errors import InputError
from .metrics.detection import DetectionSummary, summarize

DEFAULT_DIR = Path(__file__).resolve().parents[2] / "shared" / "data" / "crash"


@dataclass(frozen=True)
class Clip:
    name: str
    path: Path
    collision: bool
    light: str        # "day" or "night"
    notes: str = ""


@dataclass(frozen=True)
class Outcome:
    clip: Clip
    frames: int
    alarm_frame: int | None

    @property
    def verdict(self) -> str:
        """TP, FN (no alarm), premature (alarm in the first half), FP or TN."""
        return score(self.alarm_frame, self.frames, self.clip.collision)

    @property
    def hit(self) -> bool:
        return self.verdict in ("TP", "FP")


def crash_dir(path: str | os.PathLike | None = None) -> Path:
    """The clip folder: ``path``, else ``$LOOMGRAPH_CRASH_DIR``, else ../shared/data/crash."""
    return Path(path or os.environ.get("LOOMGRAPH_CRASH_DIR") or DEFAULT_DIR)


def load_clips(path: str | os.PathLike | None = None) -> list[Clip]:
    """The labelled clips of the folder, in labels.csv order."""
    folder = crash_dir(path)
    labels = folder / "labels.csv"
    if not labels.is_file():
        raise InputError(f"{labels}: no labels.csv; point --crash-dir (or LOOMGRAPH_CRASH_DIR) at "
                         "the crash-clip folder")
    clips = []
    with labels.open(newline="") as fh:
        for i, row in enumerate(csv.DictReader(fh), start=2):
            try:
                name, collision = row["clip"], row["collision"].strip()
            except KeyError as exc:
                raise InputError(f"{labels}: missing column {exc}") from None
            if collision not in ("0", "1"):
                raise InputError(f"{labels}:{i}: collision must be 0 or 1 (got {collision!r})")
            video = folder / f"{name}.mp4"
            if not video.is_file():
                raise InputError(f"{labels}:{i}: clip {name!r} has no file {video.name}")
            clips.append(Clip(name, video, collision == "1", (row.get("light") or "day").strip(),
                              (row.get("notes") or "").strip()))
    return clips


def score(alarm_frame: int | None, frames: int, collision: bool) -> str:
    """The verdict of one clip under the folder's scoring rule."""
    if not collision:
        return "TN" if alarm_frame is None else "FP"
    if alarm_frame is None:
        return "FN"
    return "TP" if alarm_frame >= frames / 2 else "premature"


def summarize_outcomes(outcomes: list[Outcome]) -> DetectionSummary:
    return summarize((o.clip.collision, o.hit) for o in outcomes)


def evaluate(graph, clips: list[Clip] | None = None, **run_options) -> list[Outcome]:
    """Run ``graph`` on every clip; returns one Outcome per clip."""
    from .media import open_source
    outcomes = []
    for clip in clips if clips is not None else load_clips():
        result = graph.run(open_source(clip.path), **run_options)
        outcomes.append(Outcome(clip, result.frames, result.alarm_frame))
    return outcomes
