"""On a real Dask cluster (one scheduler, two workers on 127.0.0.1), with a worker killed.

The sweep runs against the scheduler's address.  As soon as one result is in and the first
worker has just started a task, that worker is killed (SIGKILL).  Dask reschedules the task on
the other worker.  Then every task's result must be present, no task may have been computed
twice, and the results must equal those of a run on the default LocalCluster.
"""

import json
import os
import signal
import sys
from collections import Counter
from datetime import datetime

import pytest

from .conftest import (SLOW_SWEEP, attempts, cli, comparable, plan_ids, results, start, stop,
                       wait_for, write)


@pytest.fixture
def cluster(tmp_path):
    """A `dask scheduler` and two `dask worker` processes on localhost; stopped in a finally."""
    scheduler_file = tmp_path / "scheduler.json"
    procs = []
    try:
        procs.append(start(["dask", "scheduler", "--host", "127.0.0.1", "--port", "0",
                            "--no-dashboard", "--scheduler-file", str(scheduler_file)],
                           tmp_path / "scheduler.log"))
        wait_for(lambda: scheduler_file.exists() and scheduler_file.stat().st_size > 0, 60,
                 "the scheduler file")
        address = json.loads(scheduler_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        workers = []
        for name in ("w1", "w2"):
            proc = start(["dask", "worker", address, "--name", name, "--nthreads", "1",
                          "--no-nanny", "--no-dashboard", "--host", "127.0.0.1",
                          "--death-timeout", "60"], tmp_path / f"{name}.log")
            procs.append(proc)
            workers.append(proc)
        from distributed import Client
        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        yield address, workers
    finally:
        for proc in reversed(procs):
            stop(proc)


def _started_recently_on(out, pid, seconds):
    """A task the worker ``pid`` started less than ``seconds`` ago and has not finished."""
    done = set(results(out))
    now = datetime.now()
    for tid, tries in attempts(out).items():
        for a in tries:
            if a["pid"] == pid and a["status"] == "started" and tid not in done:
                started = datetime.strptime(a["started"], "%Y-%m-%dT%H:%M:%S.%f")
                if (now - started).total_seconds() < seconds:
                    return tid
    return None


def test_a_killed_worker_loses_no_task_and_repeats_none(cluster, tmp_path):
    address, (w1, w2) = cluster
    path = write(tmp_path, SLOW_SWEEP)
    out = tmp_path / "cluster_out"
    sweep = start([sys.executable, "-m", "loomgraph", "sweep", str(path), "--out", str(out),
                   "--scheduler", address, "--quiet"], tmp_path / "sweep.log")
    try:
        victim = wait_for(lambda: len(results(out)) >= 1 and _started_recently_on(out, w1.pid, 0.4)
                          if (out / "results").is_dir() else None, 120,
                          "a result and a task just started on worker w1")
        os.kill(w1.pid, signal.SIGKILL)
        w1.wait(timeout=10)
        code = sweep.wait(timeout=180)
    finally:
        stop(sweep)
    log = (tmp_path / "sweep.log").read_text()
    assert code == 0, log

    # every task's result is present
    ids = plan_ids(out)
    assert len(ids) == 8
    done = results(out)
    assert set(done) == ids, log

    # no task ran twice: exactly one computed attempt per task, and it wrote the result
    tries = attempts(out)
    for tid in ids:
        statuses = Counter(a["status"] for a in tries[tid])
        assert statuses["computed"] == 1, (tid, tries[tid])
        assert statuses["failed"] == 0
        computed = next(a for a in tries[tid] if a["status"] == "computed")
        assert done[tid]["attempt"] == computed["attempt"]
        assert done[tid]["pid"] == computed["pid"]
    # the killed task was interrupted on w1 and rescheduled on w2
    killed = [a for a in tries[victim]]
    assert [a["status"] for a in killed] == ["started", "computed"], killed
    assert killed[0]["pid"] == w1.pid and killed[1]["pid"] == w2.pid
    assert done[victim]["attempt"] == 2

    # the results equal those of a local run
    local = tmp_path / "local_out"
    run = cli("sweep", path, "--out", local, "--workers", "2", "--quiet")
    assert run.returncode == 0, run.stderr
    local_done = results(local)
    assert set(local_done) == ids
    for tid in ids:
        assert comparable(done[tid]) == comparable(local_done[tid]), tid
