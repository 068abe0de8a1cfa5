"""Mutation check of the scoring code and the collision layers: would the tests notice?

    python -m loomgraph.benchmarks.mutation [--only FILE] [--match TEXT] [--list] [--timeout S]

Each mutant is one single-line change of the kind a slip makes — an operator swapped, an
off-by-one, a boolean flipped, a constant changed, a sign — to the scoring code in
loomgraph/thesis/ (crash.py, evaluation.py, anticipation.py), the collision layers (ego_motion,
looming_cue, adaptation, looming_membrane and the excitation it shares with excitation_centre)
or the sparse warnings' feature_looms, frontal_looms and the corner tracks they share.
For each, the tests that cover the file run against a copy of the repository in a temporary
folder with the mutant in it; the mutant is
*killed* when they fail (or time out).  The repository itself is never edited.  The run
prints the kill rate per file and every survivor; the target is a kill rate of at least
90 % per file.  Exit status 1 when a mutant's line is no longer in its file (the list needs
updating) or when the unmutated copy fails its tests.

The mutants are a hand-made list aimed at the scoring rules and the layers' equations (not a
generated one: a generator's thousands of mutants would take hours at these tests' speed,
and most would be equivalent).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Mutant:
    file: str           # the repository path
    old: str            # a text that occurs exactly once in the file
    new: str
    what: str


def _m(file, what, old, new):
    return Mutant(file, old, new, what)


CRASH, EVALUATION, ANTICIPATION = ("loomgraph/thesis/crash.py",
                                   "loomgraph/thesis/evaluation.py",
                                   "loomgraph/thesis/anticipation.py")
EGO, CUE, ADAPT, MEMBRANE = ("layers/ego_motion.py", "layers/looming_cue.py",
                             "layers/adaptation.py", "layers/looming_membrane.py")
EXCITATION = "layers/_excitation.py"
LOOMS = "layers/feature_looms.py"
FRONTAL = "layers/frontal_looms.py"
TRACKS = "layers/_corner_tracks.py"

MUTANTS = [
    # ---------------------------------------------------------------- crash.py
    _m(CRASH, "the timely window opens a frame late",
       "if alarm_frame < contact_frame - before:",
       "if alarm_frame <= contact_frame - before:"),
    _m(CRASH, "the timely window closes a frame early",
       "if alarm_frame > contact_frame + after:",
       "if alarm_frame >= contact_frame + after:"),
    _m(CRASH, "the timely window 61 frames before contact",
       "TIMELY_BEFORE = 60", "TIMELY_BEFORE = 61"),
    _m(CRASH, "the timely window 6 frames after contact", "TIMELY_AFTER = 5", "TIMELY_AFTER = 6"),
    _m(CRASH, "second_half by floor division (odd frame counts)",
       "alarm_frame >= frames / 2", "alarm_frame >= frames // 2"),
    _m(CRASH, "second_half excludes its first frame",
       "alarm_frame >= frames / 2", "alarm_frame > frames / 2"),
    _m(CRASH, "an alarm on a safe clip is a TN",
       'return "TN" if alarm_frame is None else "FP"',
       'return "FP" if alarm_frame is None else "TN"'),
    _m(CRASH, "contact frame 0 refused", "if value < 0:", "if value <= 0:"),
    _m(CRASH, "a false alarm is not a hit", 'return self.verdict in ("TP", "FP")',
       'return self.verdict in ("TP",)'),
    _m(CRASH, "a contact one frame past the end accepted", "contact > count:",
       "contact > count + 1:"),
    _m(CRASH, "an empty labels.csv accepted", "    if not clips:", "    if clips is None:"),
    _m(CRASH, "a byte-order mark kept", 'data.decode("utf-8-sig")', 'data.decode("utf-8")'),
    _m(CRASH, "the field cap raised tenfold", "MAX_FIELD = 100_000", "MAX_FIELD = 1_000_000"),
    _m(CRASH, "rows numbered from the header", "rows.append((last + 1, row))",
       "rows.append((last, row))"),
    _m(CRASH, "a non-UTF-8 line numbered from 0", 'count(b"\\n") + 1', 'count(b"\\n")'),
    _m(CRASH, "the clip named '..' accepted", 'if name in (".", "..") or',
       'if name in (".",) or'),
    _m(CRASH, "duplicate clips accepted", "        if name in seen:",
       "        if name in seen and False:"),
    # ---------------------------------------------------------------- evaluation.py
    _m(EVALUATION, "the held-out clip in its own training set",
       "train = [s for s in sequences if s.key != held.key]", "train = list(sequences)"),
    _m(EVALUATION, "premature and late verdicts counted as correct",
       'return verdict == ("TP" if collision else "TN")',
       'return verdict in (("TP", "premature", "late") if collision else ("TN",))'),
    _m(EVALUATION, "the fold summary ignores false alarms",
       'return summarize((self.collisions[f.held_out], f.verdict in ("TP", "FP"))',
       'return summarize((self.collisions[f.held_out], f.verdict == "TP")'),
    _m(EVALUATION, "the first of a tie, not its middle", "return tied[len(tied) // 2]",
       "return tied[0]"),
    _m(EVALUATION, "balanced accuracy without the true-negative rate",
       "rates = ([tp / pos] if pos else []) + ([tn / neg] if neg else [])",
       "rates = ([tp / pos] if pos else [])"),
    _m(EVALUATION, "the risk role ignored",
       'name = result.roles.get("risk") or result.roles.get("response")',
       'name = result.roles.get("response")'),
    _m(EVALUATION, "past the cap, recall before false alarms",
       "within = 0 if capped else -false_alarms", "within = 0"),
    _m(EVALUATION, "the cap is exclusive",
       "false_alarms <= choice.max_false_alarms", "false_alarms < choice.max_false_alarms"),
    _m(EVALUATION, "a one-clip leave-one-out accepted", "if len(sequences) < 2:",
       "if len(sequences) < 1:"),
    _m(EVALUATION, "any alarm not missed counts as warned",
       'sum(r.verdict(choice.lead) == "warned" for r in timed)',
       'sum(r.verdict(choice.lead) != "missed" for r in timed)'),
    # ---------------------------------------------------------------- anticipation.py
    _m(ANTICIPATION, "the lead window opens a frame late",
       "if alarm_frame < contact_frame - frames(HORIZON_S, fps):",
       "if alarm_frame <= contact_frame - frames(HORIZON_S, fps):"),
    _m(ANTICIPATION, "the lead window closes a frame early",
       "if alarm_frame > contact_frame - frames(lead, fps):",
       "if alarm_frame >= contact_frame - frames(lead, fps):"),
    _m(ANTICIPATION, "a horizon of 2.5 s", "HORIZON_S = 2.0", "HORIZON_S = 2.5"),
    _m(ANTICIPATION, "lead times up to 6 frames after contact", "AFTER_S = 5 / 30",
       "AFTER_S = 6 / 30"),
    _m(ANTICIPATION, "seconds to frames truncated", "return int(round(seconds * fps))",
       "return int(seconds * fps)"),
    _m(ANTICIPATION, "the clip score stops a frame early",
       "values = values[:max(0, last + 1)]", "values = values[:max(0, last)]"),
    _m(ANTICIPATION, "ttc[at − 1] recorded as the ttc at the alarm",
       "ttc_at = float(np.asarray(ttc)[alarm_frame])",
       "ttc_at = float(np.asarray(ttc)[alarm_frame - 1])"),
    _m(ANTICIPATION, "the lead time's sign", "return (contact_frame - alarm_frame) / fps",
       "return (alarm_frame - contact_frame) / fps"),
    _m(ANTICIPATION, "tied scores taken one by one",
       "cuts = np.r_[np.flatnonzero(scores[1:] != scores[:-1]), len(scores) - 1]",
       "cuts = np.arange(len(scores))"),
    _m(ANTICIPATION, "AP without its first recall step",
       "np.diff(np.r_[0.0, recall])", "np.diff(np.r_[recall[0], recall])"),
    _m(ANTICIPATION, "a 90 % interval", "np.percentile(values, [2.5, 97.5])",
       "np.percentile(values, [5, 95])"),
    _m(ANTICIPATION, "the positives resampled as many times as the negatives",
       "rng.integers(0, positives, positives)", "rng.integers(0, positives, negatives)"),
    _m(ANTICIPATION, "the false-alarm rate not resampled",
       "float(alarmed[n].mean()) if n.size", "float(alarmed.mean()) if n.size"),
    _m(ANTICIPATION, "the lead time's mean for its median",
       "return float(np.median(values)) if values.size else math.nan",
       "return float(np.mean(values)) if values.size else math.nan"),
    _m(ANTICIPATION, "the ttc error's sign", "return self.ttc_at_alarm - lead",
       "return lead - self.ttc_at_alarm"),
    # ---------------------------------------------------------------- ego_motion.py
    _m(EGO, "the rotation's sign in the residual's x",
       "ru[i, j] = fu[i, j] - (p[0] * x - p[1] * y + p[2])",
       "ru[i, j] = fu[i, j] - (p[0] * x + p[1] * y + p[2])"),
    _m(EGO, "the rotation's sign in the residual's y",
       "rv[i, j] = fv[i, j] - (p[1] * x + p[0] * y + p[3])",
       "rv[i, j] = fv[i, j] - (-p[1] * x + p[0] * y + p[3])"),
    _m(EGO, "the repeat detector's running-average weights swapped",
       "0.9 * typical + 0.1 * change", "0.1 * typical + 0.9 * change"),
    _m(EGO, "the first x flow after a repeat not divided by its span",
       "fu = np.ascontiguousarray(flow[..., 0]) / np.float32(gap)",
       "fu = np.ascontiguousarray(flow[..., 0]) / np.float32(1.0)"),
    _m(EGO, "the first y flow after a repeat not divided by its span",
       "fv = np.ascontiguousarray(flow[..., 1]) / np.float32(gap)",
       "fv = np.ascontiguousarray(flow[..., 1]) / np.float32(1.0)"),
    _m(EGO, "a repeat does not lengthen the span", "memory.span += 1.0", "memory.span = 1.0"),
    _m(EGO, "the first frame not flagged as a repeat",
       "repeat[0] = True               # no motion has been measured yet",
       "repeat[0] = False              # no motion has been measured yet"),
    _m(EGO, "the fit's rotation sign in its reweighting",
       "ru = u - (a * x - b * y + c)", "ru = u - (a * x + b * y + c)"),
    _m(EGO, "the rigid fit keeps its expansion", "m[0, 0] = 1.0\n", "m[0, 0] = 0.0\n"),
    _m(EGO, "the noise floor ignored",
       "magnitude -= np.float32(noise_floor * _SOBEL_NOISE_GAIN * noise_level(frame))",
       "magnitude -= np.float32(0.0)"),
    _m(EGO, "the noise floor may make the weight negative",
       "np.maximum(magnitude, np.float32(0.0), out=magnitude)", "pass"),
    _m(EGO, "the noise level without the normal median's 0.6745",
       "return float(middle) / (6.0 * 0.6745)", "return float(middle) / 6.0"),
    _m(EGO, "the noise floor not passed to the kernel", "float(params.noise_floor))", "0.0)"),
    # ---------------------------------------------------------------- looming_cue.py
    _m(CUE, "edge columns' derivative over two spacings",
       "/ (max(j1 - j0, 1) * spacing)", "/ (2 * spacing)"),
    _m(CUE, "edge rows' derivative over two spacings",
       "/ (max(i1 - i0, 1) * spacing)", "/ (2 * spacing)"),
    _m(CUE, "the isotropic option ignored in the kernel",
       "d = min(dx, dy) if isotropic else 0.5 * (dx + dy)", "d = 0.5 * (dx + dy)"),
    _m(CUE, "isotropic takes the larger derivative",
       "d = min(dx, dy) if isotropic", "d = max(dx, dy) if isotropic"),
    _m(CUE, "the isotropic option not passed to the kernel",
       "bool(params.isotropic), float(context.fps)", "False, float(context.fps)"),
    _m(CUE, "a weak weight not skipped", "if sw[i, j] < _MIN_WEIGHT:", "if sw[i, j] < 0.0:"),
    _m(CUE, "each scale overwrites the cue", "if c > cue[i, j]:", "if True:"),
    _m(CUE, "the bearing term added", "fps * (d - np.sqrt(uu * uu + vv * vv) / radius)",
       "fps * (d + np.sqrt(uu * uu + vv * vv) / radius)"),
    _m(CUE, "the expansion per frame, not per second", "expansion[i, j] = fps * d",
       "expansion[i, j] = d"),
    # ---------------------------------------------------------------- adaptation.py
    _m(ADAPT, "a first frame that repeats starts the baseline",
       "    if started[0] == 0.0:\n        if repeat[0]:",
       "    if started[0] == 0.0:\n        if False:"),
    _m(ADAPT, "no warm start", "baseline[...] = x          # warm start",
       "baseline[...] = 0.0        # warm start"),
    _m(ADAPT, "repeated frames update the baseline",
       "            if not repeat[0]:\n                baseline[i, j] = b",
       "            if True:\n                baseline[i, j] = b"),
    _m(ADAPT, "repeated frames update the baseline while warming up",
       "                if not repeat[0]:\n                    baseline[i, j] +=",
       "                if True:\n                    baseline[i, j] +="),
    _m(ADAPT, "the warm-up's baseline not the mean so far", "r = max(rate, 1.0 / started[0])",
       "r = rate"),
    _m(ADAPT, "the warm-up one frame short", "if started[0] <= warm_frames:",
       "if started[0] < warm_frames:"),
    _m(ADAPT, "the warm-up in frames, not seconds", "float(round(params.warm_up * context.fps))",
       "float(round(params.warm_up))"),
    _m(ADAPT, "a negative baseline subtracted", "y[i, j] = x[i, j] - (b if b > 0.0 else 0.0)",
       "y[i, j] = x[i, j] - b"),
    _m(ADAPT, "the time constant per second, not per frame",
       "math.exp(-1.0 / (params.time_constant * context.fps))",
       "math.exp(-1.0 / params.time_constant)"),
    _m(ADAPT, "the rate is the decay", "return (1.0 - math.exp(", "return (0.0 + math.exp("),
    # ---------------------------------------------------------------- looming_membrane.py
    _m(MEMBRANE, "membrane_tau 0 holds the membrane", "if tau > 0 else 0.0",
       "if tau > 0 else 1.0"),
    _m(MEMBRANE, "the membrane time constant per frame",
       "math.exp(-1.0 / (tau * context.fps))", "math.exp(-1.0 / tau)"),
    _m(MEMBRANE, "the membrane's input not scaled by (1 − k)",
       "decay * potential[0] + (1.0 - decay) * total", "decay * potential[0] + total"),
    _m(MEMBRANE, "no floor", "e = excess(cue[i, j], floor)", "e = excess(cue[i, j], 0.0)"),
    _m(EXCITATION, "a cell under the floor counts, negatively", "return d if d > 0.0 else 0.0",
       "return d"),
    _m(MEMBRANE, "nothing excited gives ttc 0", "if drive[0] > 0.0 else np.inf",
       "if drive[0] > 0.0 else 0.0"),
    _m(MEMBRANE, "repeated frames update the membrane", "    if not repeat[0]:\n",
       "    if True:\n"),
    # ---------------------------------------------------------------- feature_looms.py
    _m(LOOMS, "τ over the window's frames, not its seconds",
       "tau = span / (fps * ls)", "tau = window / (fps * ls)"),
    _m(LOOMS, "the speed after a repeat not divided by the intervals it spans",
       "speed = np.hypot(*residual.T) * fps / gap", "speed = np.hypot(*residual.T) * fps"),
    _m(TRACKS, "a repeated frame gives no risk",
       "risk[0], ttc[0], miss[0] = memory.risk, memory.ttc, memory.miss",
       "risk[0], ttc[0], miss[0] = 0.0, memory.ttc, memory.miss"),
    _m(LOOMS, "a drift to one side counts as on course", "m = abs(vx) * tau / width",
       "m = vx * tau / width"),
    _m(LOOMS, "the sky line flipped", "below = 1.0 if c[1] >= top * h else 0.0",
       "below = 1.0 if c[1] <= top * h else 0.0"),
    _m(LOOMS, "a shrinking object is a risk", "if found is None or found[0] <= 0.0 or",
       "if found is None or"),
    _m(TRACKS, "a cut does not restart the points", "if cut[0] or memory.started == 0.0:",
       "if memory.started == 0.0:"),
    _m(TRACKS, "the streak never resets",
       "    return np.where(risky, streak + gap, rest)", "    return streak + gap"),
    _m(TRACKS, "a decaying streak holds instead",
       "rest = np.maximum(streak - gap, 0.0) if decay", "rest = streak if decay"),
    _m(LOOMS, "the camera's expansion left out of the object's velocity",
       "velocity = residual + scale * (p0 - centre)", "velocity = residual"),
    _m(LOOMS, "motion-linked groups link neighbours whatever their motion",
       "    link = near & alike\n", "    link = near\n"),
    _m(LOOMS, "motion-linked groups spread their labels one step only",
       "        labels = spread\n", "        return spread\n"),
    # ---------------------------------------------------------------- frontal_looms.py
    _m(FRONTAL, "the expansion taken as ln det A, not half of it",
       "grow = 0.5 * math.log(det)", "grow = math.log(det)"),
    _m(FRONTAL, "the deformation test left out",
       "if found is None or found[1] > max_shear or found[2].sum() < min_points:",
       "if found is None or found[2].sum() < min_points:"),
    _m(FRONTAL, "the deformation's shear term left out",
       "shear = math.hypot(0.5 * (a[0, 0] - a[1, 1]), 0.5 * (a[0, 1] + a[1, 0]))",
       "shear = abs(0.5 * (a[0, 0] - a[1, 1]))"),
    _m(FRONTAL, "a shrinking patch is a risk", "    if det <= 1.0:\n        return None\n",
       "    if det <= 0.0:\n        return None\n"),
    _m(FRONTAL, "a drift to one side counts as on course",
       "m = abs(float(np.median(velocity[mine, 0]))) * tau / width",
       "m = float(np.median(velocity[mine, 0])) * tau / width"),
    _m(FRONTAL, "the larger patches not scanned",
       "_patches(h, w, (patch, large_patch), top)", "_patches(h, w, (patch, 0.0), top)"),
]

#: the tests that cover each file (fast ones: no clip folders, no subprocess runs)
TESTS = {
    CRASH: ["tests/test_crash.py", "tests/test_evaluate_errors.py"],
    EVALUATION: ["tests/test_evaluate.py", "tests/test_evaluate_errors.py"],
    ANTICIPATION: ["tests/test_anticipation.py", "tests/test_evaluate.py"],
    EGO: ["tests/builtin_layers/test_ego_motion.py"],
    CUE: ["tests/builtin_layers/test_looming_cue.py"],
    ADAPT: ["tests/builtin_layers/test_adaptation.py"],
    MEMBRANE: ["tests/builtin_layers/test_looming_membrane.py"],
    EXCITATION: ["tests/builtin_layers/test_looming_membrane.py",
                 "tests/builtin_layers/test_excitation_centre.py"],
    LOOMS: ["tests/builtin_layers/test_feature_looms.py", "tests/test_warning_features.py"],
    FRONTAL: ["tests/builtin_layers/test_frontal_looms.py", "tests/test_warning_frontal.py"],
    TRACKS: ["tests/builtin_layers/test_feature_looms.py",
             "tests/builtin_layers/test_frontal_looms.py"],
}
#: left out: the end-to-end runs (a subprocess per clip folder; minutes per mutant)
DESELECT = "not end_to_end and not prints_per_clip and not can_choose_by_recall"

#: repository folder -> where it lives in the installed package (pyproject's package-dir)
PACKAGE_DIRS = {"loomgraph": "loomgraph", "layers": "loomgraph/layers",
                "benchmarks": "loomgraph/benchmarks", "graphs": "loomgraph/graphs"}


def make_copy(root: Path) -> Path:
    """The package laid out as installed (pkg/loomgraph with layers, benchmarks and graphs
    inside), and tests/ and graphs/ beside it as the tests expect; returns the copy's root."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.nbi", "*.nbc")
    for src, dst in PACKAGE_DIRS.items():
        shutil.copytree(REPO / src, root / "pkg" / dst, ignore=ignore, dirs_exist_ok=True)
    for folder in ("tests", "graphs", "examples"):
        if (REPO / folder).is_dir():
            shutil.copytree(REPO / folder, root / folder, ignore=ignore)
    return root


def copy_path(root: Path, file: str) -> Path:
    top, _, rest = file.partition("/")
    return root / "pkg" / PACKAGE_DIRS[top] / rest


def environment(root: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(root / "pkg")
    env["NUMBA_CACHE_DIR"] = str(root / "numba-cache")
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def run_tests(root: Path, tests: list[str], timeout: float) -> tuple[bool, float]:
    """(passed, seconds) of the tests on the copy; a timeout counts as a failure."""
    start = time.monotonic()
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
           "-k", DESELECT, *tests]
    try:
        proc = subprocess.run(cmd, cwd=root, env=environment(root), capture_output=True,
                              text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return False, time.monotonic() - start
    return proc.returncode == 0, time.monotonic() - start


def check_copy_is_imported(root: Path) -> None:
    probe = ("import loomgraph, loomgraph.layers.ego_motion as m; "
             "print(loomgraph.__file__); print(m.__file__)")
    out = subprocess.run([sys.executable, "-c", probe], cwd=root, env=environment(root),
                         capture_output=True, text=True, check=True).stdout.split()
    if not all(Path(p).resolve().is_relative_to(root.resolve()) for p in out):
        raise SystemExit(f"the copy is not what the tests import ({out}); is loomgraph "
                         "installed in a way PYTHONPATH cannot override?")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m loomgraph.benchmarks.mutation",
                                     description=__doc__.split("\n\n")[1])
    parser.add_argument("--only", metavar="FILE", help="mutate this file only "
                                                       "(e.g. layers/ego_motion.py)")
    parser.add_argument("--match", metavar="TEXT", help="only the mutants whose description "
                                                       "contains TEXT")
    parser.add_argument("--list", action="store_true", help="list the mutants and stop")
    parser.add_argument("--timeout", type=float, default=600.0, metavar="S",
                        help="seconds a mutant's tests may take (then it counts as killed)")
    args = parser.parse_args(argv)
    mutants = [m for m in MUTANTS if args.only in (None, m.file)
               and (args.match is None or args.match in m.what)]
    if not mutants:
        parser.error(f"no such mutant (files: {', '.join(TESTS)}; --list shows them)")
    if args.list:
        for m in mutants:
            print(f"{m.file}: {m.what}")
        return 0
    stale = [m for m in mutants if (REPO / m.file).read_text().count(m.old) != 1]
    if stale:
        for m in stale:
            print(f"{m.file}: the line of mutant {m.what!r} is not in the file exactly once",
                  file=sys.stderr)
        return 1
    results: dict[str, list[tuple[Mutant, bool]]] = {}
    with tempfile.TemporaryDirectory(prefix="loomgraph-mutation-") as tmp:
        root = make_copy(Path(tmp))
        check_copy_is_imported(root)
        for file in dict.fromkeys(m.file for m in mutants):
            ok, seconds = run_tests(root, TESTS[file], args.timeout)
            print(f"{file}: unmutated tests {'pass' if ok else 'FAIL'} ({seconds:.0f} s)",
                  flush=True)
            if not ok:
                return 1
        for m in mutants:
            path = copy_path(root, m.file)
            original = path.read_text()
            helper = Path(m.file).name.startswith("_")
            try:
                if helper:
                    # Numba's cache checks only a kernel's own file: the kernels that
                    # call a helper would run their cached copy of the unmutated helper
                    shutil.rmtree(root / "numba-cache", ignore_errors=True)
                path.write_text(original.replace(m.old, m.new, 1))
                passed, seconds = run_tests(root, TESTS[m.file], args.timeout)
            finally:
                path.write_text(original)
                if helper:
                    shutil.rmtree(root / "numba-cache", ignore_errors=True)
            results.setdefault(m.file, []).append((m, not passed))
            print(f"  {'killed ' if not passed else 'SURVIVED'} {m.file}: {m.what} "
                  f"({seconds:.0f} s)", flush=True)
    print("\n| file | mutants | killed | kill rate |\n|---|---|---|---|")
    total = killed = 0
    for file, rows in results.items():
        k = sum(dead for _, dead in rows)
        total, killed = total + len(rows), killed + k
        print(f"| {file} | {len(rows)} | {k} | {k / len(rows):.0%} |")
    print(f"| all | {total} | {killed} | {killed / total:.0%} |")
    survivors = [m for rows in results.values() for m, dead in rows if not dead]
    if survivors:
        print("\nSurvivors:")
        for m in survivors:
            print(f"- {m.file}: {m.what}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
