"""Stop points: named steps where a test stops the process, to see what a stop there leaves.

The run folder and the result writer call :func:`reached` at each step of writing and
committing a run, and a run calls it as ``frames N`` each time N frames are done (after
each chunk: one frame when the input is read as it comes).  Nothing happens unless the environment variable ``LOOMGRAPH_STOP_AT``
is set, as a comma-separated list of ``STEP=SIGNAL`` (``SIGNAL`` is ``KILL``, ``INT`` or
``TERM``; ``KILL`` when left out): on reaching ``STEP`` the process sends itself that
signal (``raise``: delivered to the calling thread before the call returns, and a Python
handler runs at once), so ``kill -9`` or Ctrl-C lands at an exact step instead of at a
moment a test guesses.  Several steps may be listed (a second Ctrl-C at a later step).
``LOOMGRAPH_STEPS_LOG=FILE``
appends the name of every step reached to ``FILE``, one a line, so a test can list the
steps and stop at each one.
"""

from __future__ import annotations

import os
import signal

STOP_AT = "LOOMGRAPH_STOP_AT"
STEPS_LOG = "LOOMGRAPH_STEPS_LOG"
_SIGNALS = {"KILL": signal.SIGKILL, "INT": signal.SIGINT, "TERM": signal.SIGTERM}


def reached(step: str) -> None:
    """Record ``step`` and send this process the signals ``LOOMGRAPH_STOP_AT`` names for it."""
    log = os.environ.get(STEPS_LOG)
    if log:
        with open(log, "a", encoding="utf-8") as handle:
            handle.write(step + "\n")
    spec = os.environ.get(STOP_AT)
    if not spec:
        return
    for item in spec.split(","):
        name, _, sig = item.partition("=")
        if name.strip() == step:
            signal.raise_signal(_SIGNALS.get(sig.strip().upper() or "KILL", signal.SIGKILL))
