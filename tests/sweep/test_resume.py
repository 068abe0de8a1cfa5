"""Resume: kill the sweep process itself mid-sweep (SIGKILL), rerun it, and it completes
without running the finished tasks again."""

import json
import os
import signal
import sys
from collections import Counter

from .conftest import SLOW_SWEEP, attempts, children_of, cli, plan_ids, results, start, stop, \
    wait_for, write


def test_a_killed_sweep_resumes_where_it_stopped(tmp_path):
    path = write(tmp_path, SLOW_SWEEP)
    out = tmp_path / "out"
    sweep = start([sys.executable, "-m", "loomgraph", "sweep", str(path), "--out", str(out),
                   "--workers", "1", "--quiet"], tmp_path / "first.log")
    workers: list[int] = []
    try:
        wait_for(lambda: (out / "results").is_dir() and len(results(out)) >= 2, 120,
                 "two finished tasks")
        workers = children_of(sweep.pid)     # the local cluster's processes, to clean up
        os.kill(sweep.pid, signal.SIGKILL)
        sweep.wait(timeout=10)
    finally:
        stop(sweep, workers)
    wait_for(lambda: not any(os.path.exists(f"/proc/{pid}") and _alive(pid) for pid in workers),
             30, "the killed sweep's worker processes to end")

    finished_before = set(results(out))
    ids = plan_ids(out)
    assert 2 <= len(finished_before) < len(ids)

    rerun = cli("sweep", path, "--out", out, "--workers", "2", "--quiet")
    assert rerun.returncode == 0, rerun.stderr
    assert f"{len(finished_before)} already finished" in rerun.stdout, rerun.stdout
    assert set(results(out)) == ids

    runs = sorted((json.loads(p.read_text()) for p in (out / "runs").glob("*.json")),
                  key=lambda r: r["started"])
    assert [r["status"] for r in runs] == ["running", "finished"]   # the first one was killed
    second = runs[1]["run"]
    assert runs[1]["skipped"] == len(finished_before)
    for tid, tries in attempts(out).items():
        statuses = Counter(a["status"] for a in tries)
        assert statuses["computed"] == 1, tries          # no task's result computed twice
        if tid in finished_before:
            assert not [a for a in tries if a["run"] == second], tries   # not run again
    # a task the kill interrupted was started over in the second run
    interrupted = [tid for tid, tries in attempts(out).items()
                   if any(a["status"] == "started" for a in tries)]
    for tid in interrupted:
        assert results(out)[tid]["run"] == second


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().split()[2] != "Z"
    except OSError:
        return False
