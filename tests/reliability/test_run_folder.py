"""A run folder never mixes two runs (issue 13, item 9).

A second `loomgraph run --out` into a folder holding a finished run, stopped part-way by
Ctrl-C, a double Ctrl-C or kill -9 while it writes, leaves the earlier run whole; a kill at
any step of writing and committing (each step named in loomgraph/io/faults.py) leaves one whole
run once the next run has cleaned up, at once; a run
stopped by Ctrl-C during its frames writes its partial results, marked `"complete": false`
in result.json; what a dead run left (its staging folder, temporary files) is finished or
removed by the next run.  The full-disk case is in test_disk_full.py.
"""

import csv
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from loomgraph.cli import main
from loomgraph.io.faults import STEPS_LOG, STOP_AT
from loomgraph.io.output import RUN_FILES
from loomgraph.io.run_folder import STAGING_PREFIX, clean, host_tag

from ..conftest import REPO


def digest(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.iterdir()) if p.is_file()}


def assert_one_run(out: Path) -> dict:
    """The folder holds exactly the files its result.json lists, and they agree."""
    result = json.loads((out / "result.json").read_text())
    listed = set(result["files"].values())
    present = {p.name for p in out.iterdir() if p.name in RUN_FILES}
    assert present == listed, (present, listed)
    with open(out / "frames.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == result["frames"]
    nmp = [float(r["nmp"]) if r["nmp"] else None for r in rows]
    assert nmp == result["outputs"]["nmp"]
    return result


def leftovers(out: Path) -> list[str]:
    return [p.name for p in out.iterdir() if p.name.startswith(STAGING_PREFIX)
            or p.name.endswith(".tmp")]


@pytest.fixture
def finished_run(tmp_path):
    out = tmp_path / "out"
    assert main(["run", "tpm", "stimulus:looming", "--size", "24x32", "--quiet", "--out",
                 str(out)]) == 0
    return out, digest(out)


def start_run(out: Path, *args: str, env: dict | None = None) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "loomgraph", "run", "tpm", *args, "--out",
                             str(out), "--quiet"], cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            env={**os.environ, **(env or {})})


# Each stop lands at a named step (loomgraph/io/faults.py), never at a moment guessed by a sleep:
# Ctrl-C while the probes are staged; a second Ctrl-C while the first one's clean-up runs;
# kill -9 while the probes are staged and right after the staging folder is made.
STOPS = {"sigint": ("staged probes.npz=INT", 130),
         "double-sigint": ("staged probes.npz=INT,abandoning=INT", 130),
         "kill-9": ("staged probes.npz=KILL", -signal.SIGKILL),
         "kill-9-at-mkdir": ("staging made=KILL", -signal.SIGKILL)}


@pytest.mark.parametrize("stop", list(STOPS))
def test_a_run_stopped_while_writing_leaves_the_earlier_run_whole(finished_run, stop):
    out, before = finished_run
    stop_at, status = STOPS[stop]
    proc = start_run(out, "stimulus:looming", "--size", "24x32", "--probe", "on_off.on",
                     "--probe", "denoise_on.d", env={STOP_AT: stop_at})
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == status, err
    assert "Traceback" not in err
    # Ctrl-C cleans up its staging folder; kill -9 and a second Ctrl-C leave it behind
    assert bool(leftovers(out)) == (stop != "sigint"), leftovers(out)
    assert digest(out) == before              # the earlier run, byte for byte
    assert_one_run(out)
    # the next run removes what the dead one left at once and replaces the earlier run whole
    assert main(["run", "tpm", "stimulus:translating", "--size", "24x32", "--quiet",
                 "--no-plot", "--out", str(out)]) == 0
    assert not leftovers(out)
    result = assert_one_run(out)
    assert result["source"].startswith("stimulus:translating") and result["complete"]
    assert "nmp.png" not in {p.name for p in out.iterdir()}


@pytest.fixture(scope="module")
def probed_result():
    """A run with probes and no plot: written over an earlier run with a plot and no probes,
    it moves files in (frames.csv, probes.npz, result.json) and removes one (nmp.png)."""
    from loomgraph import load
    from loomgraph.io.inputs import open_input

    graph = load("tpm")
    return graph.run(open_input("stimulus:translating", (24, 32), 30.0), size=(24, 32),
                     probes=["on_off.on"])


def _write_in_child(result, out: Path, stop_at: str | None, log: Path | None) -> int:
    """write_result in a forked child (set to stop at a step); its wait status."""
    from loomgraph.io.output import write_result

    pid = os.fork()
    if pid == 0:                                   # the child: write, or be stopped
        code = 1
        try:
            os.environ.pop(STOP_AT, None)
            if stop_at:
                os.environ[STOP_AT] = stop_at
            if log:
                os.environ[STEPS_LOG] = str(log)
            write_result(result, out, plot=False)
            code = 0
        finally:
            os._exit(code)
    return os.waitpid(pid, 0)[1]


def test_a_kill_at_any_step_of_writing_leaves_one_whole_run(finished_run, probed_result,
                                                            tmp_path):
    earlier, before = finished_run
    log = tmp_path / "steps.log"
    status = _write_in_child(probed_result, tmp_path / "rehearsal", None, log)
    assert os.waitstatus_to_exitcode(status) == 0
    steps = log.read_text().splitlines()
    for step in ("staging made", "staging owned", "staged probes.npz", "journal written",
                 "removed nmp.png", "moved probes.npz", "moved result.json", "moved all"):
        assert step in steps, steps
    committed = steps.index("journal written")
    for index, step in enumerate(steps):
        out = tmp_path / f"step{index}"
        shutil.copytree(earlier, out)
        status = _write_in_child(probed_result, out, step, None)
        assert os.waitstatus_to_exitcode(status) == -signal.SIGKILL, step
        if index < committed:
            assert digest(out) == before, step       # the earlier run untouched
        clean(out, RUN_FILES)                        # what the next run does first
        assert not leftovers(out), (step, leftovers(out))
        result = assert_one_run(out)
        # killed after its commit point, the run is the one in the folder; before, the earlier
        source = "translating" if index >= committed else "looming"
        assert result["source"].startswith(f"stimulus:{source}"), step


def test_ctrl_c_during_the_frames_writes_a_partial_run_marked_incomplete(tmp_path):
    out = tmp_path / "out"
    # read as it comes (one frame a chunk), Ctrl-C once 25 of the 1,000 frames are done:
    # stopped at that step by the run itself, not by a signal timed against it
    proc = start_run(out, "stimulus:looming:leading_frames=1000", "--size", "24x32",
                     "--realtime", "--fps", "50", "--no-plot", env={STOP_AT: "frames 25=INT"})
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 130, err
    assert "interrupted: stopped after 25 frames" in err
    result = assert_one_run(out)
    assert result["complete"] is False
    assert result["frames_expected"] >= 1000 and result["frames"] == 25


def test_a_complete_run_says_so(finished_run):
    out, _ = finished_run
    result = assert_one_run(out)
    assert result["complete"] is True and result["frames"] == result["frames_expected"] > 0


def _dead_pid() -> int:
    proc = subprocess.Popen(["true"])
    proc.wait()
    return proc.pid


def _staging(out: Path, pid: int, files: dict[str, str], journal: dict | None) -> Path:
    staging = out / f"{STAGING_PREFIX}{pid}.abcd1234"
    staging.mkdir()
    (staging / "owner.json").write_text(json.dumps({"pid": pid, "host": os.uname().nodename,
                                                    "started": time.time()}))
    for name, text in files.items():
        (staging / name).write_text(text)
    if journal is not None:
        (staging / "commit.json").write_text(json.dumps(journal))
    return staging


def test_a_commit_cut_short_by_a_dead_process_is_finished_by_the_next_run(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "frames.csv").write_text("new csv")           # already moved before the kill
    (out / "probes.npz").write_text("old probes")        # the earlier run's, to be removed
    (out / "nmp.png").write_text("old plot")
    _staging(out, _dead_pid(), {"nmp.png": "new plot", "result.json": "new json"},
             {"files": ["frames.csv", "nmp.png", "result.json"], "remove": ["probes.npz"]})
    clean(out, RUN_FILES)
    assert {p.name: p.read_text() for p in out.iterdir()} == {
        "frames.csv": "new csv", "nmp.png": "new plot", "result.json": "new json"}


def test_stale_files_of_dead_runs_are_removed_and_live_ones_kept(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    dead = _staging(out, _dead_pid(), {"frames.csv": "x"}, None)
    alive = _staging(out, os.getppid(), {"frames.csv": "x"}, None)  # a live process's
    old = out / ".probes.npz.k2j4h1x9.tmp"              # an earlier version's name: no pid
    old.write_bytes(b"\0" * 1000)
    os.utime(old, (time.time() - 3600,) * 2)
    young = out / ".outputs.npz.q8w7e6r5.tmp"           # may still be being written
    young.write_bytes(b"\0")
    orphan = out / f".probes.npz.p{_dead_pid()}.abc123.tmp"
    orphan.write_bytes(b"\0")
    mine = out / ".notes.txt.tmp"                        # not loomgraph's: never touched
    mine.write_bytes(b"\0")
    os.utime(mine, (time.time() - 3600,) * 2)
    # named by pid and host, without owner.json: this host's dead one goes, another host's
    # (whose pid cannot be checked from here) stays
    unowned = out / f"{STAGING_PREFIX}{_dead_pid()}.{host_tag()}.5e5e5e5e"
    unowned.mkdir()
    elsewhere = out / f"{STAGING_PREFIX}{_dead_pid()}.{host_tag('another-host')}.6f6f6f6f"
    elsewhere.mkdir()
    clean(out, RUN_FILES)
    assert sorted(p.name for p in out.iterdir()) == sorted([alive.name, young.name, mine.name,
                                                            elsewhere.name])
    assert not dead.exists()
