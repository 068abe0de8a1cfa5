"""The result of running a graph on a clip."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Result:
    """Per-frame outputs of one run.

    ``outputs`` maps each named graph output to an array with one entry per frame
    (shape ``(T,)`` for scalar and flag outputs, ``(T, H, W)`` for frame outputs).
    ``probes`` maps ``"node.port"`` to the probed values, shaped the same way.
    ``alarm_frame`` is the first frame where the output with the ``alarm`` role
    is true (by default the output named ``alarm``; see :data:`loomgraph.schema.ROLES`),
    or None.  ``roles`` maps each role the graph declares to its output name.
    ``interrupted``: the run stopped early at a Ctrl-C (``stop_on_interrupt``);
    ``parallel``: the compiled loop used several cores.
    """

    graph: str
    fps: float
    frames: int
    outputs: dict[str, np.ndarray] = field(default_factory=dict)
    probes: dict[str, np.ndarray] = field(default_factory=dict)
    alarm_frame: int | None = None
    source: str | None = None
    params: dict[str, object] = field(default_factory=dict)
    thresholds: dict[str, float] = field(default_factory=dict)
    elapsed_s: float | None = None
    roles: dict[str, str] = field(default_factory=dict)
    interrupted: bool = False
    parallel: bool = False

    def scalar_outputs(self) -> dict[str, np.ndarray]:
        """The outputs with one number per frame (scalar and flag ports)."""
        return {k: v for k, v in self.outputs.items() if v.ndim == 1}

    def frame_outputs(self) -> dict[str, np.ndarray]:
        """The outputs with one array per frame."""
        return {k: v for k, v in self.outputs.items() if v.ndim > 1}
