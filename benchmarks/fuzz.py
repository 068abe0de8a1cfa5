"""The command line fuzzed at benchmark size: how many hostile argument vectors, what exit codes.

    python -m loomgraph.benchmarks.fuzz [--examples 10000] [--seed 0] [--time-bound 120]
                                        [--json FILE [--resume]]

Each example is an argument vector for one ``loomgraph`` command, drawn by Hypothesis from
the parser itself (every command, a random subset of its flags; numbers in every spelling,
sizes, ``--set`` and ``--probe`` junk, paths of every file type: missing, folders, empty and
junk files, FIFOs, devices, broken and looping links, files in place of folders).  Each runs
in this process through :func:`loomgraph.cli.main`, under a time bound (SIGALRM), with its
output captured.  An example *violates* the command line's contract when it

* raises out of ``main`` (what a user would see as a traceback), or prints a traceback;
* does not end within the time bound (a hang);
* exits with another status than 0 or 2 (1 is ``diff``'s "the graphs differ");
* exits 2 without exactly one ``loomgraph: error:`` line, or with ``-q`` prints more.

The report gives the examples run, each command's exit codes, the violations with their
argument vectors, and the time taken; ``--json`` writes it as JSON too, and rewrites it
(atomically: a temporary file renamed over it) after every example while the run goes on,
with ``"complete": false`` until the last one, so a run that is stopped leaves the report of
the examples it ran.  ``--resume`` continues such a partial report: with the same seed the
same argument vectors are drawn again, the ones already run are drawn but not called (the
last one is checked against the report), and the counts go on from the report's.  The exit
status is 1 when there was a violation.  ``tests/reliability/test_fuzz_cli.py`` runs the
same cases at CI size (150 derandomized examples) and fails on the first violation.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import signal
import sys
import tempfile
import time
import traceback
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import seed as seeded
from hypothesis import strategies as st

TIME_BOUND_S = 120        # per argument vector; a cold Numba cache compiles a graph in ~30 s
ALLOWED_EXIT = {"diff": {0, 1, 2}}        # diff(1) convention: 1 when the graphs differ

# numbers in every spelling; large counts stay out because a huge frame count is a valid
# (merely long) request
NUMBERS = ["0", "-0", "1", "2", "3", "-1", "-5", "0.5", ".5", "3.", "1e1", "1e-300", "1e400",
           "-1e400", "nan", "NaN", "inf", "-inf", "+3", "0x10", "0o7", "0b1", "1_0", "٣", "³",
           "1/2", "", " ", " 3 ", "abc", "true", "None", "[1]", "--", "-"]
SIZES = ["24x32", "8x8", "1x1", "2x3", "24X32", "0x5", "5x0", "-5x5", "5x-5", "x", "5", "5x",
         "x5", "24x32x3", "nanxnan", "infx8", "1e1x2e1", "٣x٣", " 24x32 ", "24,32", "24*32",
         "0x10x8", "", "abc"]
STIMULI = ["stimulus:looming:approach_frames=8,leading_frames=1",
           "stimulus:translating", "stimulus:looming:approach_frames=-1",
           "stimulus:looming:nope=1", "stimulus:nope", "stimulus:", "stimulus:looming:x",
           "camera:abc", "http://127.0.0.1:9/x.mp4"]
GRAPH_NAMES = ["tpm", "yue_rind_2006", "nope", "tpm.yaml", "../tpm", ""]
SETS = ["nmp.beta=0.01", "nmp.beta=nan", "nmp.beta=1e400", "nmp.beta=abc", "nmp.nope=1",
        "nope.x=1", "nmp=1", "=1", "nmp.beta=", "a.b.c=1", "beta=2"]
PROBES = ["on_off.on", "nope.x", "on_off", "", "on_off.nope", "nmp.nmp"]
JUNK = ["", " ", "-", "--", "abc", "..", "\u00fc\u00f1", "a" * 300, "-x", "--nope"]
NAMES = ["looming", "translating", "drive", "list", "nmp", "photoreceptor", "chapter99"]

# what a valid call of each command is given first to stay cheap; the drawn flags come
# after, so they override these where they are drawn.  The target is the handling of bad
# input, not the speed of good runs.
CHEAP = {"bench": ["--frames", "3", "--repeat", "1", "--size", "8x8", "--no-yardsticks",
                   "tpm"],
         "sweep": ["--dry-run"], "run": ["--size", "8x8"],
         "reproduce": ["--quick", "--only", "no_such_section"],
         "serve": ["--check"]}
# never drawn: bench's graph list (CHEAP names one: all graphs would be slow), evaluate's
# cross-validation (a sweep of thousands of runs)
SLOW = {"bench": {"graph"}, "evaluate": {"--cv", "--sweep", "--workers"}}
# optional positionals always given: enhance with no input enhances the built-in photographs
ALWAYS = {"enhance": {"input"}}


def hostile_paths(root: Path) -> list[str]:
    """Make paths of every file type under ``root``; return them with system ones."""
    from loomgraph.model.graphfiles import bundled

    tpm = bundled("tpm").read_text()
    (root / "folder").mkdir()
    (root / "empty.yaml").write_text("")
    (root / "junk.yaml").write_bytes(bytes(range(256)) * 4)
    (root / "graph.yaml").write_text(tpm)
    (root / "\u00fc \u00f1.yaml").write_text(tpm)
    (root / "not_a_graph.yaml").write_text("loomgraph: 1\nname: x\nnodes: [1, 2]\n")
    (root / "sweep.yaml").write_text(
        "sweep: 1\nname: fuzz\nrun: {size: [8, 8], mode: python}\nmodels:\n  D: {graph: tpm}\n"
        "datasets:\n  loom: {stimulus: looming, params: {approach_frames: 8}}\n")
    np.save(root / "frames.npy", np.random.default_rng(0).integers(0, 255, (4, 8, 8), np.uint8))
    (root / "junk.npy").write_bytes(b"\x93NUMPY junk")
    (root / "junk.mp4").write_bytes(b"\x00\x00\x00\x18ftypmp42" + bytes(200))
    (root / "clips").mkdir()
    (root / "clips" / "labels.csv").write_text("clip,collision\nc01,maybe\n")
    (root / "probes").mkdir()
    (root / "probes" / "probes.npz").write_bytes(b"PK junk")
    os.symlink(root / "gone", root / "broken_link")
    os.symlink(root / "loop", root / "loop")
    paths = [root / name for name in ("folder", "empty.yaml", "junk.yaml", "graph.yaml",
                                      "\u00fc \u00f1.yaml", "not_a_graph.yaml", "sweep.yaml",
                                      "frames.npy", "junk.npy", "junk.mp4", "clips", "probes",
                                      "broken_link", "loop", "missing.yaml")]
    paths += [root / "empty.yaml" / "under_a_file", root / "folder" / ""]
    if hasattr(os, "mkfifo"):
        os.mkfifo(root / "fifo")
        paths.append(root / "fifo")
    paths += ["/dev/null", "/dev/zero", "/proc/self/nope", "/dev/null/x"]
    return [str(p) for p in paths]


def hostile_outs(root: Path) -> list[str]:
    """Output paths: fresh ones under ``root`` (the working folder), and hostile ones.  Never
    a system folder that exists and is writable (the fuzzing may run as root)."""
    (root / "hostile_file").write_text("a file where a folder is expected\n")
    return [str(root / "out"), str(root / "out" / "deep" / "er"), "", " ", "/dev/null",
            "/dev/null/x", "/proc/self/nope", str(root / "hostile_file")]


def commands() -> dict[str, argparse.ArgumentParser]:
    """Every command of the command line and its parser, read from the parser itself."""
    from loomgraph.cli import build_parser

    for action in build_parser()._actions:     # argparse keeps its subparsers here only
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    raise AssertionError("the parser has no commands")


def _values_for(dest: str, action: argparse.Action, paths, outs) -> list[str]:
    """The pool of values for one option or positional, chosen by what it names."""
    name = dest.lower()
    choices = [str(c) for c in action.choices] if action.choices else []
    if choices:
        return choices + JUNK[:4]
    if name in ("size",):
        return SIZES
    if name in ("fps", "frames", "repeat", "workers", "takes", "seed", "columns", "frame",
                "scale"):
        return NUMBERS
    if name == "set":
        return SETS
    if name == "probe":
        return PROBES
    if name == "out":
        return outs
    if name in ("graph", "a", "b", "base"):
        return GRAPH_NAMES + paths
    if name == "input":
        return STIMULI + paths
    if name in ("name", "chapter", "cue", "enhancer"):
        return NAMES + paths[:4] + JUNK
    return paths + JUNK


def draw_argv(draw, command: str, parser: argparse.ArgumentParser, paths, outs) -> list[str]:
    """One argument vector for ``command``: positionals in order, then a random subset of
    its flags with values from their pools, sometimes a junk token anywhere, sometimes -q."""
    argv = [command] + CHEAP.get(command, [])
    slow = SLOW.get(command, set())
    for action in parser._actions:
        if action.option_strings or action.dest in ("help",):
            continue
        if action.dest in slow:               # e.g. bench's graph: given by CHEAP
            continue
        if (action.nargs in ("?", "*") and action.dest not in ALWAYS.get(command, ())
                and draw(st.booleans())):
            continue
        argv.append(draw(st.sampled_from(_values_for(action.dest, action, paths, outs))))
    flags = [a for a in parser._actions if a.option_strings and a.dest != "help"
             and a.dest not in slow and not (set(a.option_strings) & slow)]
    for action in draw(st.lists(st.sampled_from(flags), max_size=4, unique_by=id)
                       if flags else st.just([])):
        argv.append(draw(st.sampled_from(action.option_strings)))
        if action.nargs != 0:
            argv.append(draw(st.sampled_from(_values_for(action.dest, action, paths, outs))))
    if command in ("evaluate", "robustness"):  # never the real crash clips: too slow here
        argv += ["--clips", draw(st.sampled_from(paths))]
    if draw(st.integers(0, 9)) == 0:          # a stray token somewhere
        argv.insert(draw(st.integers(1, len(argv))), draw(st.sampled_from(JUNK + NUMBERS)))
    return (["-q"] if draw(st.booleans()) else []) + argv


class _TimeBound(BaseException):
    pass


def _alarm(signum, frame):
    raise _TimeBound()


def call(argv: list[str], time_bound: float = TIME_BOUND_S) -> tuple[int | str, str]:
    """Run ``loomgraph ARGV`` in this process; its exit status (``"hang"`` past the time
    bound, ``"raised"`` when an exception left ``main``) and what it printed on stderr (both
    ``sys.stderr`` and what libraries wrote to file descriptor 2)."""
    from loomgraph.cli import main

    err = io.StringIO()
    previous = signal.signal(signal.SIGALRM, _alarm)
    with tempfile.TemporaryFile() as native:
        sys.stderr.flush()
        saved = os.dup(2)
        os.dup2(native.fileno(), 2)
        signal.setitimer(signal.ITIMER_REAL, time_bound)
        try:
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                try:
                    code: int | str = main(argv)
                except SystemExit as exc:     # --help / --version / argparse's usage errors
                    code = 0 if exc.code is None else exc.code if isinstance(exc.code, int) else 2
        except _TimeBound:
            code = "hang"
        except Exception:                      # what the user would see as a traceback
            code = "raised"
            err.write(traceback.format_exc())
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
            os.dup2(saved, 2)
            os.close(saved)
        native.seek(0)
        printed = native.read().decode("utf-8", "replace")
    return code, printed + err.getvalue()


def violation(command: str, argv: list[str], code: int | str, err: str) -> str | None:
    """What is wrong with this outcome, or None when it keeps the contract."""
    if code in ("hang", "raised"):
        return code
    if code not in ALLOWED_EXIT.get(command, {0, 2}):
        return f"exit {code}"
    if "Traceback" in err:
        return "traceback"
    errors = [line for line in err.splitlines() if line.startswith("loomgraph: error:")]
    if code == 2 and len(errors) != 1:
        return f"{len(errors)} error lines"
    if code == 2 and argv[0] == "-q":
        if [line for line in err.strip().splitlines() if line.strip()] != errors:
            return "more than the error line with -q"
    if code != 2 and errors:
        return "an error line without exit 2"
    return None


class ResumeMismatch(Exception):
    """The partial report does not continue this run (another seed, another draw)."""


def write_atomically(path: Path, report: dict) -> None:
    """Write ``report`` as JSON to ``path`` so that a reader (or a stopped run) only ever
    sees a whole report: a temporary file beside it, renamed over it."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(report, indent=1))
    os.replace(tmp, path)


def _report(outcomes: dict, violations: list, seconds: float, *, seed, requested: int,
            last_argv, complete: bool) -> dict:
    return {"examples": sum(sum(c.values()) for c in outcomes.values()),
            "examples_requested": requested, "seed": seed, "complete": complete,
            "seconds": round(seconds, 1),
            "exit_codes": {k: dict(sorted(v.items())) for k, v in sorted(outcomes.items())},
            "violations": violations, "last_argv": last_argv}


def fuzz(examples: int, seed: int | None, time_bound: float, root: Path,
         progress: Path | None = None, resume: dict | None = None) -> dict:
    """Run ``examples`` drawn argument vectors in ``root`` (the working folder); the report.

    ``progress``: a file the report so far is written to (atomically) after every example.
    ``resume``: a partial report of the same run (same seed and size) to continue: its
    examples are drawn again but not run, and its counts are carried on."""
    paths, outs = hostile_paths(root), hostile_outs(root)
    parsers = commands()
    outcomes: dict[str, dict[str, int]] = {}
    violations: list[dict] = []
    skip, last_argv, earlier_s = 0, None, 0.0
    if resume is not None:
        if resume.get("seed") != seed or resume.get("examples_requested") != examples:
            raise ResumeMismatch(
                f"the report was made with --seed {resume.get('seed')} --examples "
                f"{resume.get('examples_requested')}; resume with the same ones")
        outcomes = {k: dict(v) for k, v in resume["exit_codes"].items()}
        violations = list(resume["violations"])
        skip, last_argv = resume["examples"], resume.get("last_argv")
        earlier_s = resume["seconds"]
    drawn, mismatch = 0, []
    start = time.monotonic()

    def report(complete: bool) -> dict:
        return _report(outcomes, violations, earlier_s + time.monotonic() - start, seed=seed,
                       requested=examples, last_argv=last_argv, complete=complete)

    @settings(max_examples=examples, deadline=None, database=None,
              derandomize=seed is None, suppress_health_check=list(HealthCheck))
    @given(st.data())
    def one(data):
        nonlocal drawn, last_argv
        if mismatch:                          # not the same run: draw no more (see below)
            return
        command = data.draw(st.sampled_from(sorted(parsers)))
        argv = draw_argv(data.draw, command, parsers[command], paths, outs)
        drawn += 1
        # the working folder is a fresh temporary one in each run: compared without it
        portable = [a.replace(str(root), "$ROOT") for a in argv]
        if drawn < skip:                      # run before the resumed report was written
            return
        if drawn == skip:
            if portable != last_argv:     # raised after the run: Hypothesis would shrink it
                mismatch.append(f"example {drawn} is drawn as {portable}, the report's last "
                                f"one was {last_argv}: not the same run")
            return
        code, err = call(argv, time_bound)
        counts = outcomes.setdefault(command, {})
        counts[str(code)] = counts.get(str(code), 0) + 1
        wrong = violation(command, argv, code, err)
        if wrong:
            violations.append({"argv": argv, "violation": wrong, "stderr": err[-2000:]})
        last_argv = portable
        if progress is not None:
            write_atomically(progress, report(complete=False))

    if seed is not None:
        one = seeded(seed)(one)
    one()
    if mismatch:
        raise ResumeMismatch(mismatch[0])
    return report(complete=True)


def print_report(report: dict) -> None:
    print(f"{report['examples']} argument vectors in {report['seconds']:.0f} s, "
          f"{len(report['violations'])} violations")
    print(f"{'command':<12} exit codes (count)")
    for command, counts in report["exit_codes"].items():
        print(f"{command:<12} " + ", ".join(f"{code}: {n}" for code, n in counts.items()))
    for v in report["violations"]:
        print(f"VIOLATION {v['violation']}: loomgraph {' '.join(map(repr, v['argv']))}")
        print("    " + v["stderr"].strip().replace("\n", "\n    "))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m loomgraph.benchmarks.fuzz",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--examples", type=int, default=10_000,
                        help="argument vectors to run (default 10000)")
    parser.add_argument("--seed", type=int, default=None,
                        help="draw at random from this seed (default: derandomized)")
    parser.add_argument("--time-bound", type=float, default=TIME_BOUND_S,
                        help="seconds one call may take before it counts as a hang")
    parser.add_argument("--json", type=Path, metavar="FILE",
                        help="also write the report here as JSON (rewritten after every "
                             "example, so a stopped run leaves a partial report)")
    parser.add_argument("--resume", action="store_true",
                        help="continue the partial report in --json FILE (same --seed and "
                             "--examples) instead of starting over")
    args = parser.parse_args(argv)
    if args.examples < 1:
        parser.error("--examples must be at least 1")
    resume = None
    if args.resume:
        if args.json is None:
            parser.error("--resume continues the report of --json FILE; give --json")
        try:
            resume = json.loads(args.json.read_text())
        except (OSError, ValueError) as exc:
            parser.error(f"--resume: cannot read the report {args.json}: {exc}")
        if not isinstance(resume, dict) or not {"examples", "exit_codes", "violations",
                                                  "seconds"} <= set(resume):
            parser.error(f"--resume: {args.json} is not a report of this benchmark")
        if (resume.get("seed"), resume.get("examples_requested")) != (args.seed, args.examples):
            parser.error(f"--resume: the report was made with --seed {resume.get('seed')} "
                         f"--examples {resume.get('examples_requested')}; resume with the "
                         f"same ones")
        if resume.get("complete"):             # nothing left to run
            print_report(resume)
            return 1 if resume["violations"] else 0
    json_out = args.json.resolve() if args.json else None
    here = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="loomgraph-fuzz-") as tmp:
        os.chdir(tmp)                 # relative outputs ("out") land in the scratch folder
        try:
            report = fuzz(args.examples, args.seed, args.time_bound, Path(tmp),
                          progress=json_out, resume=resume)
        except ResumeMismatch as exc:
            parser.error(f"--resume: {exc}")
        finally:
            os.chdir(here)
    print_report(report)
    if json_out:
        write_atomically(json_out, report)
    return 1 if report["violations"] else 0


if __name__ == "__main__":
    sys.exit(main())
