"""Bad sweep files fail before any task runs: one line naming file, line and key; exit 2."""

import re

import pytest

from loomgraph.cli import main
from loomgraph.sweep import load_sweep

from .conftest import QUICK_SWEEP, write

GOOD_MODEL = "  D: {graph: tpm}\n"


def sweep_with(body_models: str = GOOD_MODEL, extra: str = "", datasets: str | None = None) -> str:
    datasets = datasets or "  loom: {stimulus: looming}\n"
    return (f"sweep: 1\nname: bad\nrun: {{size: [24, 32], mode: interpreted}}\nmodels:\n{body_models}"
            f"datasets:\n{datasets}{extra}")


def run_bad(capsys, tmp_path, text):
    path = write(tmp_path, text)
    out = tmp_path / "out"
    code = main(["sweep", str(path), "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert not out.exists(), "the sweep started although its file is bad"
    return err, path


BAD_EDITS = {
    "missing node": (
        "  bad:\n    graph: tpm\n    edits:\n      - set: {nmp.beta: 0.3}\n      - remove: denoise_of\n",
        9, "models.bad.edits[1].remove.node: no node 'denoise_of' (did you mean 'denoise_off'?)"),
    "wrong parameter name": (
        "  bad:\n    graph: tpm\n    edits:\n      - set: {nmp.bta: 0.3}\n",
        8, "models.bad.edits[0].set.nmp.bta: node 'nmp' (nmp) has no parameter 'bta' "
           "(did you mean 'beta'?)"),
    "kind mismatch after rewiring": (
        "  bad:\n    graph: tpm\n    edits:\n"
        "      - remove: {node: denoise_on, rewire: {d: competition.mp}}\n",
        8, "models.bad.edits[0].remove: after the edits, graph 'tpm'"),
}


@pytest.mark.parametrize("case", list(BAD_EDITS))
def test_a_bad_edit_fails_before_any_task_runs(capsys, tmp_path, case):
    models, line, needle = BAD_EDITS[case]
    err, path = run_bad(capsys, tmp_path, sweep_with(models))
    assert err.startswith(f"loomgraph: error: {path}:{line}: "), err
    assert needle in err, err
    if case == "kind mismatch after rewiring":  # the graph loader's own message
        assert "port kinds differ: competition.mp is scalar" in err
        assert "lateral_on.x expects frame" in err


BAD_FILES = {
    "unknown top-level key": (sweep_with(extra="metric: [d_r]\n"), "unknown key 'metric'",
                              "did you mean 'metrics'"),
    "no version": ("name: x\nmodels: {}\n", "add `sweep: 1`"),
    "yaml syntax": ("sweep: 1\nname: [x\n", "YAML syntax error"),
    "unknown graph": (sweep_with("  D: {graph: tmp}\n"), "models.D.graph", "does not load"),
    "unknown model key": (sweep_with("  D: {grph: tpm}\n"), "unknown key 'grph'",
                          "did you mean 'graph'"),
    "unknown edit": (sweep_with("  D: {graph: tpm, edits: [{delete: ffi}]}\n"),
                     "unknown edit 'delete'"),
    "grid parameter": (sweep_with(extra="parameters:\n  - grid: {nmp.bta: [1, 2]}\n"),
                       "parameters[0].grid.nmp.bta", "has no parameter 'bta'"),
    "grid value": (sweep_with(extra="parameters:\n  - grid: {t_c: [5, lots]}\n"),
                   "parameters[0].grid.t_c", "valid number"),
    "block kind": (sweep_with(extra="parameters:\n  - grids: {t_c: [5]}\n"),
                   "unknown key 'grids'", "did you mean 'grid'"),
    "distribution": (sweep_with(extra="parameters:\n  - random: {samples: 3, space: {t_c: {normal: [1, 2]}}}\n"),
                     "parameters[0].random.space.t_c", "uniform"),
    "empty range": (sweep_with(extra="parameters:\n  - random: {samples: 3, space: {t_c: {uniform: [9, 2]}}}\n"),
                    "is empty"),
    "block model": (sweep_with(extra="parameters:\n  - grid: {t_c: [5]}\n    models: [E]\n"),
                    "parameters[0].models[0]", "no model 'E'"),
    "stimulus": (sweep_with(datasets="  loom: {stimulus: loomin}\n"), "datasets.loom.stimulus",
                 "did you mean 'looming'"),
    "stimulus parameter": (sweep_with(datasets="  loom: {stimulus: looming, params: {sped: [1]}}\n"),
                           "datasets.loom.params", "sped"),
    "dataset kind": (sweep_with(datasets="  loom: {video: a.mp4}\n"), "datasets.loom",
                     "exactly one of `stimulus:`, `crash:` or `files:`"),
    "files": (sweep_with(datasets="  mine: {files: [nothing/*.mp4]}\n"), "datasets.mine.files[0]",
              "matches no file"),
    "probe": (sweep_with(extra="record: {probes: [denoise_on.q]}\n"), "record.probes[0]",
              "has no port 'q'"),
    "metric": (sweep_with(extra="metrics: [d_r, recall]\n"), "metrics[1]"),
    "loe options": (sweep_with(extra="metrics: [loe]\n"), "metrics[0]", "metric_options"),
    "tuning": (sweep_with(extra="tuning: {train: loom, holdout: lom}\n"), "tuning.holdout",
               "did you mean 'loom'"),
}


@pytest.mark.parametrize("case", list(BAD_FILES))
def test_bad_sweep_files(capsys, tmp_path, case):
    text, *needles = BAD_FILES[case]
    err, path = run_bad(capsys, tmp_path, text)
    assert re.match(rf"loomgraph: error: {re.escape(str(path))}(:\d+)?: ", err), err
    for needle in needles:
        assert needle in err, err


def test_crash_clip_names_are_checked(capsys, tmp_path, crash_dir):
    text = sweep_with(datasets=f"  clips: {{crash: {{dir: {crash_dir}, clips: [c13, c99]}}}}\n")
    err, _ = run_bad(capsys, tmp_path, text)
    assert "datasets.clips.crash.clips[1]: no clip 'c99'" in err


def test_the_quick_sweep_expands_as_written(tmp_path):
    sweep = load_sweep(write(tmp_path, QUICK_SWEEP))
    # D: baseline + t_c 5, 20; none: baseline — each on 2 noise levels + 1 translating
    assert len(sweep.tasks) == (3 + 1) * 3
    labels = {(t["model"], t["point"], t["dataset"], t["item"]) for t in sweep.tasks}
    assert ("D", "t_c=5", "noise", "k=0") in labels
    assert ("none", "baseline", "translating", "translating") in labels
    assert not any(t["model"] == "none" and t["point"] != "baseline" for t in sweep.tasks)
    assert len({t["id"] for t in sweep.tasks}) == len(sweep.tasks)
    noise = [t for t in sweep.tasks if t["dataset"] == "noise"]
    assert all(t["collision"] is True for t in noise)
    assert all(t["collision"] is False for t in sweep.tasks if t["dataset"] == "translating")


def test_task_ids_are_stable_and_follow_the_content(tmp_path):
    a = load_sweep(write(tmp_path, QUICK_SWEEP, "a.yaml"))
    b = load_sweep(write(tmp_path, QUICK_SWEEP + "\n# a comment\n", "b.yaml"))
    assert [t["id"] for t in a.tasks] == [t["id"] for t in b.tasks]
    c = load_sweep(write(tmp_path, QUICK_SWEEP.replace("k: [0, 30]", "k: [0, 40]"), "c.yaml"))
    changed = {t["id"] for t in c.tasks} ^ {t["id"] for t in a.tasks}
    assert len(changed) == 2 * 4   # the k=30 tasks of the four model/point pairs, both ways


def test_random_search_is_seeded(tmp_path):
    text = sweep_with(extra="parameters:\n  - random:\n      samples: 5\n      seed: 7\n"
                            "      space: {nmp.beta: {uniform: [0.1, 0.5]}, alarm.n_sp: {randint: [2, 4]},\n"
                            "              t_c: {loguniform: [2, 40]}, lateral_on.weights: {choice: [ring8, w8]}}\n")
    one = load_sweep(write(tmp_path, text, "one.yaml"))
    two = load_sweep(write(tmp_path, text, "two.yaml"))
    assert [p.values for p in one.points] == [p.values for p in two.points]
    assert len(one.points) == 5
    for p in one.points:
        assert 0.1 <= p.values["nmp.beta"] <= 0.5
        assert p.values["alarm.n_sp"] in (2, 3, 4)
        assert 2 <= p.values["t_c"] <= 40
        assert p.values["lateral_on.weights"] in ("ring8", "w8")
    other = load_sweep(write(tmp_path, text.replace("seed: 7", "seed: 8"), "three.yaml"))
    assert [p.values for p in other.points] != [p.values for p in one.points]


def test_dry_run_lists_the_tasks(capsys, tmp_path):
    path = write(tmp_path, QUICK_SWEEP)
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--dry-run"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "12 tasks" in out[0]
    assert len(out) == 2 + 12
    assert all("pending" in line for line in out[2:])
    assert not (tmp_path / "out").exists()
