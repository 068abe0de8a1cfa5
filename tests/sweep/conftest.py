"""Helpers for the sweep tests: sweep files, the CLI in a subprocess, the results folder."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections import defaultdict
from pathlib import Path

import pytest

# Eight tasks of about a second each: TPM and its no-D ablation on four backgrounds, in the
# pure-Python executor at 24 x 32 px, so a worker or the sweep can be killed mid-task.
SLOW_SWEEP = """\
sweep: 1
name: slow
run: {size: [24, 32], mode: python}
models:
  D: {graph: tpm}
  none:
    graph: tpm
    edits: [{remove: denoise_on}, {remove: denoise_off}]
datasets:
  loom:
    stimulus: looming
    params: {background_lum: [255, 191, 128, 64], approach_frames: 200, supersample: 1}
"""

# A quick sweep (interpreted executor, 35 frames a task).
QUICK_SWEEP = """\
sweep: 1
name: quick
description: a small sweep for the tests
thesis: |
  Fig. 3.9: with the D layer the NMP curves stay consistent across noise levels.
run: {size: [24, 32], mode: interpreted}
models:
  D: {graph: tpm}
  none:
    graph: tpm
    edits:
      - remove: denoise_on
      - remove: denoise_off
parameters:
  - grid: {}
  - grid: {t_c: [5, 20]}
    models: [D]
datasets:
  noise: {stimulus: noisy_looming, params: {k: [0, 30]}}
  translating: {stimulus: translating}
metrics: [d_r, f_a, accuracy, alarm_frame, time, nmp_max]
record: {probes: [on_off.on, competition.on]}
"""


def write(folder: Path, text: str, name: str = "sweep.yaml") -> Path:
    path = folder / name
    path.write_text(text)
    return path


def cli(*args, timeout: float = 180, **kwargs) -> subprocess.CompletedProcess:
    """``python -m loomgraph ARGS`` in a subprocess."""
    return subprocess.run([sys.executable, "-m", "loomgraph", *map(str, args)], capture_output=True,
                          text=True, timeout=timeout, **kwargs)


def start(args: list[str], log: Path) -> subprocess.Popen:
    """A background process in its own session, output to ``log``."""
    handle = open(log, "w")
    return subprocess.Popen(args, stdout=handle, stderr=subprocess.STDOUT, start_new_session=True)


def stop(proc: subprocess.Popen, descendants: list[int] = ()) -> None:
    """End ``proc`` and the processes it started (by pid), waiting a bounded time."""
    import psutil
    pids = list(descendants)
    try:
        pids += [c.pid for c in psutil.Process(proc.pid).children(recursive=True)]
    except psutil.NoSuchProcess:
        pass
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)
    for pid in pids:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def children_of(pid: int) -> list[int]:
    import psutil
    try:
        return [c.pid for c in psutil.Process(pid).children(recursive=True)]
    except psutil.NoSuchProcess:
        return []


def results(out: Path) -> dict[str, dict]:
    return {p.stem: json.loads(p.read_text()) for p in (out / "results").glob("*.json")}


def attempts(out: Path) -> dict[str, list[dict]]:
    found = defaultdict(list)
    for p in sorted((out / "attempts").glob("*/*.json")):
        found[p.parent.name].append(json.loads(p.read_text()))
    return dict(found)


def plan_ids(out: Path) -> set[str]:
    return {t["id"] for t in json.loads((out / "plan.json").read_text())["tasks"]}


def comparable(record: dict) -> dict:
    """What must be equal between two runs of a task: metrics (not timings) and curves."""
    from loomgraph.sweep.metrics import TIMINGS
    metrics = {k: v for k, v in record["metrics"].items() if k not in TIMINGS}
    return {"metrics": metrics, "curves": record["curves"],
            "labels": [record[k] for k in ("model", "point", "dataset", "item")]}


def wait_for(condition, timeout: float, what: str, interval: float = 0.05):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(interval)
    pytest.fail(f"timed out after {timeout:.0f} s waiting for {what}")
