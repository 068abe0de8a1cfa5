"""The synthetic looming and translating events of thesis 3.2.5 (Fig. 3.12, Table 3.2).

The thesis tests each model on a looming black disk (1 x 1 to 40 x 40 px, growing
exponentially), a 20 x 20 px black disk translating left to right at loom-like
(accelerating) speed, and four 5 x 5 px black disks leaving the centre at constant speed,
at "speeds" of 10, 20 and 30 px/s and on backgrounds I_b = 1, 0.75, 0.5 and 0.25 (grey
levels 255, 191, 128, 64; the object is 0).  The thesis does not say how a speed applies to
the looming disk, so loomgraph fixes one reading for every event — the mean speed of the
moving edge, in px/s:

* **looming**: the disk's edge (its radius) grows at ``speed`` px/s on average, i.e. the
  diameter goes from 1 to 40 px in ``(40 - 1) / 2 / speed`` s (1.95 s at 10 px/s, 0.65 s
  at 30 px/s), along the exponential profile;
* **translating**: the disk's mean speed over its crossing is ``speed`` px/s (loom-like:
  its position follows the same exponential profile, slow at first and fastest at the end);
* **diverging**: each of the four disks moves outwards at a constant ``speed`` px/s until
  it has left the frame horizontally (``(W/2 + diameter) / speed`` s).

:func:`table_3_2_events` lists the 12 looming and 24 translating sequences.
"""

from __future__ import annotations

from dataclasses import dataclass

SPEEDS = (10, 20, 30)                      # px/s
BACKGROUNDS = (1.0, 0.75, 0.5, 0.25)       # I_b; grey level = round(255 · I_b)


@dataclass(frozen=True)
class Event:
    """One synthetic sequence: a stimulus name and its parameter overrides."""

    kind: str            # "looming", "translating" or "diverging"
    speed: float         # px/s, as defined in the module docs
    background: float    # I_b
    stimulus: str
    overrides: dict

    @property
    def looming(self) -> bool:
        """True for a collision event (a detection is expected)."""
        return self.kind == "looming"

    @property
    def label(self) -> str:
        return f"{self.kind} {self.speed:g} px/s, I_b {self.background:g}"


def background_lum(background: float) -> float:
    """Grey level of a background I_b (1 → 255, 0.75 → 191, 0.5 → 128, 0.25 → 64)."""
    return float(round(255 * background))


def looming_event(speed: float, background: float = 1.0, *, start_size: float = 1.0,
                  end_size: float = 40.0) -> Event:
    approach_time = (end_size - start_size) / 2 / speed
    return Event("looming", speed, background, "looming",
                 {"object_lum": 0, "background_lum": background_lum(background),
                  "start_size": start_size, "end_size": end_size, "motion": "exponential",
                  "approach_time": approach_time})


def translating_event(speed: float, background: float = 1.0, *, diameter: float = 20.0) -> Event:
    return Event("translating", speed, background, "translating",
                 {"object_lum": 0, "background_lum": background_lum(background),
                  "diameter": diameter, "speed": speed, "motion": "exponential"})


def diverging_event(speed: float, background: float = 1.0, *, width: int = 128,
                    diameter: float = 5.0) -> Event:
    return Event("diverging", speed, background, "diverging",
                 {"object_lum": 0, "background_lum": background_lum(background), "count": 4,
                  "diameter": diameter, "speed": speed, "motion": "constant",
                  "duration": (width / 2 + diameter) / speed})


def table_3_2_events(speeds=SPEEDS, backgrounds=BACKGROUNDS, *, width: int = 128) -> list[Event]:
    """Every looming, translating and diverging event over ``speeds`` × ``backgrounds``."""
    events = []
    for background in backgrounds:
        for speed in speeds:
            events.append(looming_event(speed, background))
            events.append(translating_event(speed, background))
            events.append(diverging_event(speed, background, width=width))
    return events
