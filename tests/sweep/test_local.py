"""A sweep on the default LocalCluster: results, tables, a failing task, resume by rerun."""

import csv
import json

import pytest

from .conftest import QUICK_SWEEP, attempts, cli, plan_ids, results, write


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("quick")
    (folder / "broken.mp4").write_text("not a video")
    line = "  translating: {stimulus: translating}\n"
    text = QUICK_SWEEP.replace(line, line + "  broken: {files: [broken.mp4], collision: true}\n")
    path = write(folder, text)
    out = folder / "out"
    first = cli("sweep", path, "--out", out, "--workers", "2")
    second = cli("sweep", path, "--out", out, "--workers", "1")
    return path, out, first, second


def test_every_task_has_a_result_or_a_recorded_failure(quick_run):
    _, out, first, _ = quick_run
    assert first.returncode == 1, first.stderr      # some tasks failed, the sweep went on
    ids = plan_ids(out)
    assert len(ids) == 4 * 4
    done = results(out)
    failures = {p.stem: json.loads(p.read_text()) for p in (out / "failures").glob("*.json")}
    assert set(done) | set(failures) == ids
    assert len(failures) == 4 and all(f["dataset"] == "broken" for f in failures.values())
    assert all("broken.mp4" in f["error"] for f in failures.values())
    assert "4 failed" in first.stdout


def test_results_hold_metrics_curves_and_probe_images(quick_run):
    _, out, _, _ = quick_run
    for record in results(out).values():
        assert record["status"] == "ok"
        m = record["metrics"]
        assert m["frames"] == len(record["curves"]["nmp"])
        assert m["verdict"] in ("TP", "FN", "FP", "TN")
        assert set(record["probes"]) == {"on_off.on", "competition.on"}
        assert record["probes"]["on_off.on"]["png"]
        assert record["attempt"] == 1 and record["worker"].startswith("tcp://127.0.0.1")


def test_tables(quick_run):
    _, out, _, _ = quick_run
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert len(rows) == 16
    assert {r["status"] for r in rows} == {"ok", "failed"}
    summary = {(r["model"], r["point"], r["dataset"]): r
               for r in csv.DictReader((out / "summary.csv").open())}
    noise = summary[("D", "baseline", "noise")]
    assert noise["tasks"] == "2" and noise["d_r"] in ("0", "0.5", "1")
    assert summary[("D", "baseline", "translating")]["f_a"] in ("0", "1")


def test_a_rerun_skips_finished_tasks_and_retries_failed_ones(quick_run):
    _, out, first, second = quick_run
    assert "12 already finished" in second.stdout, second.stdout
    runs = sorted(json.loads(p.read_text())["run"] for p in (out / "runs").glob("*.json"))
    assert len(runs) == 2
    for tid, tries in attempts(out).items():
        in_second = [a for a in tries if a["run"] == runs[1]]
        if tid in results(out):
            assert not in_second       # finished in the first run: not run again
        else:
            assert [a["status"] for a in in_second] == ["failed"]   # retried, failed again
