"""The command line's argument vector, fuzzed (issue 13): every command, with flags and values
drawn by Hypothesis — numbers in every spelling, sizes, ``--set`` overrides, and paths of every
file type (missing, folders, empty and junk files, FIFOs, devices, broken and looping links,
files in place of folders). Whatever the argument vector, ``loomgraph`` must end within a time
bound with exit status 0 or 2 (1 only where a command documents it: ``diff`` for "the graphs
differ"), and never with a traceback; with ``-q`` an exit 2 prints exactly one line,
``loomgraph: error: ...``.

The commands and their flags are read from the parser itself, so a new command or flag is
fuzzed without editing this file. Values are kept cheap where a valid call does real work
(frame counts, sizes, the sweep runs ``--dry-run``, ``evaluate`` and ``reproduce`` get no real
data): the target is the handling of bad input, not the speed of good runs.

``LOOMGRAPH_FUZZ_EXAMPLES=N`` sets the number of examples and draws them at random (the
nightly size); at CI size they are derandomized.
"""

from __future__ import annotations

import json
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from loomgraph.benchmarks.fuzz import (call, commands, draw_argv, hostile_outs, hostile_paths,
                                       violation)

NIGHTLY = os.environ.get("LOOMGRAPH_FUZZ_EXAMPLES")
EXAMPLES = int(NIGHTLY or "150")


@pytest.fixture(scope="module")
def paths(tmp_path_factory):
    """Paths of every file type, made once for the module."""
    return hostile_paths(tmp_path_factory.mktemp("hostile"))


def test_any_argument_vector_ends_in_0_or_2_without_a_traceback(paths, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)               # relative outputs ("out") land here
    parsers = commands()
    outs = hostile_outs(tmp_path)
    seen: dict[tuple, int] = {}

    @settings(max_examples=EXAMPLES, deadline=None, derandomize=NIGHTLY is None,
              suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow,
                                     HealthCheck.data_too_large])
    @given(st.data())
    def check(data):
        command = data.draw(st.sampled_from(sorted(parsers)))
        argv = draw_argv(data.draw, command, parsers[command], paths, outs)
        code, err = call(argv)
        seen[(command, code)] = seen.get((command, code), 0) + 1
        assert violation(command, argv, code, err) is None, (argv, code, err)

    check()
    print(sorted(seen.items(), key=str))
    drawn = {command for command, _ in seen}
    assert len(drawn) >= min(len(parsers), EXAMPLES // 10), seen     # every command was drawn
    finished = sum(n for (_, code), n in seen.items() if code == 0)
    assert finished >= sum(seen.values()) // 10, seen    # not only errors: valid calls too


def test_a_violation_is_told_from_a_clean_answer():
    """The contract the fuzzing checks, on outcomes made by hand."""
    assert violation("run", ["run"], 2, "loomgraph: error: x\n") is None
    assert violation("run", ["-q", "run"], 2, "loomgraph: warning: w\nloomgraph: error: x\n")
    assert violation("run", ["run"], 2, "") == "0 error lines"
    assert violation("run", ["run"], 1, "") == "exit 1"
    assert violation("diff", ["diff"], 1, "") is None
    assert violation("run", ["run"], 0, "Traceback (most recent call last):") == "traceback"
    assert violation("run", ["run"], "hang", "") == "hang"
    code, err = call(["validate", "/nonexistent/g.yaml"])
    assert code == 2 and err.startswith("loomgraph: error:")


def _counting_calls(monkeypatch, stop_after=None):
    """Replace the CLI call of the benchmark by a cheap stand-in whose exit status is read
    off the argument vector; Ctrl-C at call ``stop_after`` (a benchmark run stopped)."""
    from loomgraph.benchmarks import fuzz

    calls = []

    def fake_call(argv, time_bound=None):
        if stop_after is not None and len(calls) == stop_after:
            raise KeyboardInterrupt
        calls.append(argv)
        return (0, "") if len(argv) % 2 else (2, "loomgraph: error: x\n")

    monkeypatch.setattr(fuzz, "call", fake_call)
    return calls


def test_a_stopped_benchmark_run_leaves_its_partial_report_and_resumes(tmp_path, monkeypatch):
    """The benchmark's JSON report is rewritten (atomically) after every example, marked
    incomplete; resumed with the same seed, the run ends with the uninterrupted run's counts,
    calling only the examples not yet run."""
    from loomgraph.benchmarks import fuzz

    whole = tmp_path / "whole"
    whole.mkdir()
    all_calls = _counting_calls(monkeypatch)
    expected = fuzz.fuzz(12, 5, 10, whole, progress=tmp_path / "whole.json")
    assert expected["complete"] and expected["examples"] == 12 == len(all_calls)

    report = tmp_path / "report.json"
    first = tmp_path / "first"
    first.mkdir()
    _counting_calls(monkeypatch, stop_after=5)
    with pytest.raises(KeyboardInterrupt):
        fuzz.fuzz(12, 5, 10, first, progress=report)
    partial = json.loads(report.read_text())
    assert partial["complete"] is False and partial["examples"] == 5
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")] == []

    second = tmp_path / "second"          # another working folder, as in a new process
    second.mkdir()
    resumed_calls = _counting_calls(monkeypatch)
    resumed = fuzz.fuzz(12, 5, 10, second, progress=report, resume=partial)
    assert len(resumed_calls) == 7
    assert [a.replace(str(second), "$ROOT") for a in resumed_calls[0]] == \
        [a.replace(str(whole), "$ROOT") for a in all_calls[5]]
    assert resumed["complete"] and resumed["exit_codes"] == expected["exit_codes"]
    assert resumed["examples"] == 12 and json.loads(report.read_text())["examples"] == 12


def test_a_benchmark_report_of_another_run_is_not_resumed(tmp_path, monkeypatch, capsys):
    from loomgraph.benchmarks import fuzz

    report = tmp_path / "report.json"
    _counting_calls(monkeypatch, stop_after=3)
    work = tmp_path / "work"
    work.mkdir()
    with pytest.raises(KeyboardInterrupt):
        fuzz.fuzz(12, 5, 10, work, progress=report)
    _counting_calls(monkeypatch)
    with pytest.raises(SystemExit) as stopped:
        fuzz.main(["--examples", "12", "--seed", "6", "--json", str(report), "--resume"])
    assert stopped.value.code == 2 and "--resume" in capsys.readouterr().err
    assert json.loads(report.read_text())["examples"] == 3      # left as it was
