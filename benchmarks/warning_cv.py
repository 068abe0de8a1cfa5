"""The collision warning (graphs/warning.yaml) on the crash clips: lead-time scoring,
leave-one-clip-out cross-validation of its readout, ablations and robustness checks.

    python -m loomgraph.benchmarks.warning_cv [--clips DIR] [--out out/warning_cv]
                                              [--no-robustness]
    python -m loomgraph.benchmarks.warning_cv --features [--no-ablations]   # warning_features.yaml

The expensive front end (scene cut, ego-motion, expansion) runs once per clip and transform
and is cached in ``<out>/cache/*.npz``; the object tracks and the threshold are run from the
cache, so a sweep of the readout takes seconds per point.  Scoring (the clip folder's lead
rule): a collision clip is warned at lead L when its first alarm falls in
[contact − 2 s, contact − L]; an earlier one is premature; any alarm on a no-collision clip
is a false alarm.  The timely rule is [contact − 2 s, contact + 5 frames].
"""

from __future__ import annotations

import argparse
import functools
import itertools
import json
import math
import os
import time
from pathlib import Path

import numpy as np

import loomgraph
from loomgraph.thesis.crash import load_clips
from loomgraph.model.layer import Context
from loomgraph.testing import call_kernel
from loomgraph.layers.feature_looms import FeatureLooms
from loomgraph.layers.object_tracks import ObjectTracks
from loomgraph.io.media import open_source
from loomgraph.io.output import atomic_write_text

GRAPH = Path(__file__).resolve().parents[1] / "graphs" / "warning.yaml"
LGMD = Path(__file__).resolve().parents[1] / "graphs" / "collision.yaml"
#: the sparse feature-track variant: its front end (luminance, scene cut) and its grid
FEATURES = Path(__file__).resolve().parents[1] / "graphs" / "warning_features.yaml"
FEATURES_FRONT = ("luminance", "scene_cut.cut")
FEATURES_GRID = {"min_age": (0.1, 0.2), "top": (0.3, 0.45), "inlier_px": (1.0, 1.7)}
LEADS = (0.0, 0.5, 1.0, 1.5)
WINDOW = 2.0                   # s: an alarm earlier than this before contact is premature
LATE = 5 / 30                  # s: the timely rule accepts an alarm this long after contact
FRONT = ("luminance", "scene_cut.cut", "ego_motion.u", "ego_motion.v", "ego_motion.weight",
         "ego_motion.scale", "ego_motion.repeat", "cue.expansion", "ego_motion.warped")
#: the readout grid searched by the cross-validation: object_tracks parameters
GRID = {"min_speed": (0.05, 0.15)}
THRESHOLDS = tuple(np.round(np.arange(0.3, 0.91, 0.05), 2))
#: ablations: one change of the readout each (the graph variants in graphs/warning_*.yaml)
ABLATIONS = {
    "full graph": {},
    "no course test (warning_no_course)": {"max_miss": 0.0},
    "no persistence (warning_no_persistence)": {"min_age": 0.0, "keep_for": 0.0},
    "box growth, not feature points (warning_box_size)": {"max_points": 0},
    "flow divergence only (warning_divergence)": {"size_weight": 0.0},
    "no edge rule (warning_edge)": {"edge": False},
    "candidates from the flow only (warning_flow_only)": {"change": 0.0},
}


# --------------------------------------------------------------------------- transforms

def _frames(clip):
    return np.stack(list(open_source(clip.path)))


TRANSFORMS = {
    "original": lambda f, fps: (f, fps),
    "half_fps": lambda f, fps: (f[::2], fps / 2),
    "reversed": lambda f, fps: (f[::-1].copy(), fps),
    "mirrored": lambda f, fps: (f[:, :, ::-1].copy(), fps),
    "dimmed": lambda f, fps: ((f.astype(np.float32) * 0.3).astype(f.dtype), fps),
    "noise": lambda f, fps: (np.clip(f.astype(np.float32) + np.random.default_rng(0).normal(
        0, 6, f.shape), 0, 255).astype(f.dtype), fps),
}


def front(graph, clip, transform, cache: Path, probes=FRONT, tag=""):
    """The front end's outputs on one clip under one transform (cached)."""
    path = cache / f"{clip.name}_{transform}{tag}.npz"
    if path.is_file():
        data = np.load(path)
        return {k: data[k] for k in data.files}
    frames, fps = TRANSFORMS[transform](_frames(clip), 30.0)
    result = graph.run(frames, fps=fps, probes=probes)
    data = {k: np.asarray(v) for k, v in result.probes.items()}
    data["fps"] = np.array(fps)
    cache.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, **data)
    os.replace(tmp, path)
    return data


def lgmd_alarm(clip, cache: Path):
    """collision.yaml's first alarm on the clip (its parameters are fixed: every fold of its
    own cross-validation chose them), cached."""
    path = cache / f"{clip.name}_lgmd.json"
    if path.is_file():
        return json.loads(path.read_text())["alarm"]
    alarm = loomgraph.load(LGMD).run(open_source(clip.path)).alarm_frame
    cache.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, json.dumps({"alarm": alarm}))
    return alarm


def either(a, b):
    """The first alarm of ``a OR b``."""
    return b if a is None else a if b is None else min(a, b)


def readout(data, **params):
    """object_tracks on cached front-end outputs: (risk, ttc, miss, bearing_x, bearing_y)
    per frame, exactly as the graph computes them (the kernel called as the executors call
    it, :func:`loomgraph.testing.call_kernel`)."""
    p = ObjectTracks.Params(**params)
    u = data["ego_motion.u"]
    ctx = Context(fps=float(data["fps"]), height=u.shape[1], width=u.shape[2])
    state = ObjectTracks.initial_state(p, ctx)
    flag = lambda x: np.array([bool(x)])
    rows = np.zeros((len(u), 5))
    for t in range(len(u)):
        inputs = [u[t], data["ego_motion.v"][t], data["ego_motion.weight"][t],
                  data["cue.expansion"][t], np.array([data["ego_motion.scale"][t]]),
                  data["luminance"][t], data["ego_motion.warped"][t],
                  flag(data["ego_motion.repeat"][t]), flag(data["scene_cut.cut"][t])]
        outs = call_kernel(ObjectTracks, p, ctx, inputs, t=t, state=state)
        rows[t] = [o[0] for o in outs]
    return rows


@functools.lru_cache(maxsize=1)
def _features_params():
    """The looms node's parameters as warning_features.yaml sets them."""
    return loomgraph.load(FEATURES).nodes["looms"].params.model_dump()


def feature_readout(data, **params):
    """feature_looms on cached luminance and cuts: (risk, ttc, miss, bearing_x, bearing_y)
    per frame, exactly as warning_features.yaml computes them; ``params`` override the
    graph's own."""
    p = FeatureLooms.Params(**{**_features_params(), **params})
    lum = data["luminance"]
    ctx = Context(fps=float(data["fps"]), height=lum.shape[1], width=lum.shape[2])
    state = FeatureLooms.initial_state(p, ctx)
    rows = np.zeros((len(lum), 5))
    for t in range(len(lum)):
        inputs = [lum[t], np.array([bool(data["scene_cut.cut"][t])])]
        outs = call_kernel(FeatureLooms, p, ctx, inputs, t=t, state=state)
        rows[t] = [o[0] for o in outs]
    return rows


#: ablations and variants of the sparse warning: one change of its layer each, the rest of the
#: grid searched
FEATURES_ABLATIONS = {
    "warning_features": {},
    "no course test (max_miss 0)": {"max_miss": 0.0},
    "no steadiness (min_age 0)": {"min_age": 0.0},
    "no sky line (top 0)": {"top": 0.0},
    "groups of neighbours that moved alike (link 0.1)": {"link": 0.1},
    "streaks that decay instead of restarting (streak decay)": {"streak": "decay"},
}


def features_main(clips, out, cache, lowest=0.3, ablations=True):
    """The sparse feature-track variant (warning_features.yaml): the same leave-one-clip-out
    protocol over FEATURES_GRID and the thresholds from ``lowest`` to 0.9, for the graph
    and (``ablations``) each of FEATURES_ABLATIONS."""
    graph = loomgraph.load(FEATURES)
    datas = {c.name: front(graph, c, "original", cache, FEATURES_FRONT, "_features")
             for c in clips}
    thresholds = np.round(np.arange(lowest, 0.91, 0.05), 2)
    rows, details = [], []
    for name, edit in FEATURES_ABLATIONS.items():
        if edit and not ablations:
            continue
        grid = {k: ((edit[k],) if k in edit else v) for k, v in FEATURES_GRID.items()}
        fixed = {k: v for k, v in edit.items() if k not in grid}
        risks = {}
        for values in itertools.product(*grid.values()):
            params = tuple(sorted(zip(grid, values)))
            risks[params] = {c.name: feature_readout(datas[c.name], **dict(params), **fixed)
                             for c in clips}
            print(f"  {name}: grid point", dict(params), flush=True)
        points = [(p, th) for p in risks for th in thresholds]
        alarms, chosen = cross_validate(clips, risks, points)
        cv = summary(clips, verdicts(clips, alarms))
        params, th = choose(points, risks, clips)
        ins_alarms = {c.name: first_alarm(risks[params][c.name][:, 0], th) for c in clips}
        ins = summary(clips, verdicts(clips, ins_alarms))
        rows += [(f"{name}, thresholds {lowest:g}–0.9, cross-validated", cv),
                 (f"{name}, thresholds {lowest:g}–0.9, in-sample", ins)]
        details += [f"\n{name}: in-sample point {dict(params)}, threshold {th}.",
                    f"In-sample verdicts: {verdicts(clips, ins_alarms)}",
                    f"Cross-validated verdicts: {verdicts(clips, alarms)}",
                    f"Cross-validated points: {chosen}"]
        print(table(rows[-2:]), flush=True)
    report = ["## The sparse feature-track variant (warning_features.yaml)\n", table(rows),
              *details]
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / f"features_{lowest:g}.md", "\n".join(report) + "\n")
    print("\n".join(report))


# --------------------------------------------------------------------------- scoring

def first_alarm(risk, threshold):
    hits = np.flatnonzero(risk > threshold)
    return int(hits[0]) if hits.size else None


def lead_of(clip, alarm, fps, frames_scale=1.0):
    """Seconds from the first alarm to contact (None: no alarm); ``frames_scale`` maps the
    run's frames to the clip's (2 at half the frame rate)."""
    if alarm is None:
        return None
    return (clip.contact_frame - alarm * frames_scale) / 30.0


def verdicts(clips, alarms, fps_scale=None):
    """Per clip: 'FP'/'TN' on a negative; on a collision the lead in s, 'premature', 'late'
    or 'FN'."""
    out = {}
    for clip in clips:
        a = alarms[clip.name]
        if not clip.collision:
            out[clip.name] = "TN" if a is None else "FP"
            continue
        lead = lead_of(clip, a, 30.0, (fps_scale or {}).get(clip.name, 1.0))
        if lead is None:
            out[clip.name] = "FN"
        elif lead > WINDOW:
            out[clip.name] = "premature"
        elif lead < -LATE:
            out[clip.name] = "late"
        else:
            out[clip.name] = round(lead, 2)
    return out


def summary(clips, v):
    pos = [c for c in clips if c.collision]
    neg = [c for c in clips if not c.collision]
    timed = lambda c, L: isinstance(v[c.name], float) and v[c.name] >= L - 1e-9
    recall = {L: sum(timed(c, L) for c in pos) / max(len(pos), 1) for L in LEADS}
    timely = sum(isinstance(v[c.name], float) for c in pos) / max(len(pos), 1)
    fa = sum(v[c.name] == "FP" for c in neg)
    return {"recall": recall, "timely_recall": timely, "false_alarms": fa, "negatives": len(neg),
            "timely_bacc": (timely + 1 - fa / max(len(neg), 1)) / 2,
            "leads": [v[c.name] for c in pos if isinstance(v[c.name], float)]}


def choose(points, risks, train, fa_cap=1, fallback=None):
    """The point (params, threshold) with the best recall at 0.5 s on ``train`` with at most
    ``fa_cap`` false alarms; ties broken by the timely recall, then the middle tied point."""
    scored = []
    for i, (params, th) in enumerate(points):
        alarms = {c.name: either(first_alarm(risks[params][c.name][:, 0], th),
                                 (fallback or {}).get(c.name)) for c in train}
        s = summary(train, verdicts(train, alarms))
        ok = s["false_alarms"] <= fa_cap
        scored.append(((ok, s["recall"][0.5] if ok else -s["false_alarms"],
                        s["timely_bacc"]), i))
    best = max(k for k, _ in scored)
    tied = [i for k, i in scored if k == best]
    return points[tied[len(tied) // 2]]


def cross_validate(clips, risks, points, fallback=None):
    """Leave one clip out: choose on the other clips, score the held-out one.  ``fallback``
    (clip → first alarm of another readout) is OR-ed with the warning, in the choice too."""
    alarms, chosen = {}, {}
    for held in clips:
        train = [c for c in clips if c is not held]
        params, th = choose(points, risks, train, fallback=fallback)
        alarms[held.name] = either(first_alarm(risks[params][held.name][:, 0], th),
                                   (fallback or {}).get(held.name))
        chosen[held.name] = (dict(params), th)
    return alarms, chosen


def table(rows):
    head = ("| graph | recall 0 s | 0.5 s | 1.0 s | 1.5 s | false alarms | timely bal. acc. "
            "| leads (s) |\n|---|---|---|---|---|---|---|---|")
    lines = [head]
    for name, s in rows:
        r = s["recall"]
        lines.append(f"| {name} | {r[0.0]:.2f} | **{r[0.5]:.2f}** | {r[1.0]:.2f} | "
                     f"{r[1.5]:.2f} | {s['false_alarms']} of {s['negatives']} | "
                     f"{s['timely_bacc']:.2f} | {', '.join(f'{x:g}' for x in s['leads'])} |")
    return "\n".join(lines)


def sweep(clips, datas, base=None):
    """Risk curves of every grid point on every clip (one readout run per point)."""
    risks = {}
    for values in itertools.product(*GRID.values()):
        params = tuple(sorted({**(base or {}), **dict(zip(GRID, values))}.items()))
        risks[params] = {c.name: readout(datas[c.name], **dict(params)) for c in clips}
    points = [(p, th) for p in risks for th in THRESHOLDS]
    return risks, points


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clips", default=None, help="clip folder (default: the crash folder)")
    ap.add_argument("--out", default="out/warning_cv")
    ap.add_argument("--no-robustness", action="store_true")
    ap.add_argument("--no-ablations", action="store_true")
    ap.add_argument("--only", help="the readout of one ablation only (its name's start)")
    ap.add_argument("--features", action="store_true",
                    help="the sparse feature-track variant (warning_features.yaml) only")
    ap.add_argument("--lowest-threshold", type=float, default=0.3,
                    help="with --features: the grid's lowest threshold (default 0.3)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    cache = out / "cache"
    clips = load_clips(args.clips)
    if args.features:
        features_main(clips, out, cache, args.lowest_threshold,
                      ablations=not args.no_ablations)
        return
    graph = loomgraph.load(GRAPH)
    t0 = time.time()
    datas = {c.name: front(graph, c, "original", cache) for c in clips}
    print(f"front end: {time.time() - t0:.0f} s", flush=True)
    report, figures = [], {}

    rows = []
    for name, edit in ABLATIONS.items():
        if (args.no_ablations and edit) or (edit and args.only and not name.startswith(args.only)):
            continue
        risks, points = sweep(clips, datas, edit)
        alarms, chosen = cross_validate(clips, risks, points)
        cv = summary(clips, verdicts(clips, alarms))
        params, th = choose(points, risks, clips)
        insample_alarms = {c.name: first_alarm(risks[params][c.name][:, 0], th) for c in clips}
        ins = summary(clips, verdicts(clips, insample_alarms))
        rows += [(f"{name}, cross-validated", cv), (f"{name}, in-sample", ins)]
        figures[name] = {"cv": cv, "in_sample": ins, "in_sample_point": [dict(params), th],
                         "cv_verdicts": verdicts(clips, alarms),
                         "in_sample_verdicts": verdicts(clips, insample_alarms),
                         "cv_points": chosen}
        print(table(rows[-2:]), flush=True)
        print("  in-sample point", dict(params), th, verdicts(clips, insample_alarms), flush=True)
    # the warning OR the LGMD readout of collision.yaml (graphs/warning_lgmd.yaml)
    lgmd = {c.name: lgmd_alarm(c, cache) for c in clips}
    rows.append(("collision.yaml (the LGMD readout alone, its fixed point)",
                 summary(clips, verdicts(clips, lgmd))))
    risks, points = sweep(clips, datas)
    alarms, chosen = cross_validate(clips, risks, points, fallback=lgmd)
    cv = summary(clips, verdicts(clips, alarms))
    params_l, th_l = choose(points, risks, clips, fallback=lgmd)
    ins_alarms = {c.name: either(first_alarm(risks[params_l][c.name][:, 0], th_l), lgmd[c.name])
                  for c in clips}
    ins = summary(clips, verdicts(clips, ins_alarms))
    rows += [("warning OR LGMD (warning_lgmd), cross-validated", cv),
             ("warning OR LGMD (warning_lgmd), in-sample", ins)]
    figures["warning OR LGMD"] = {"cv": cv, "in_sample": ins,
                                  "in_sample_point": [dict(params_l), th_l],
                                  "cv_verdicts": verdicts(clips, alarms),
                                  "in_sample_verdicts": verdicts(clips, ins_alarms),
                                  "lgmd_verdicts": verdicts(clips, lgmd)}
    print(table(rows[-3:]), flush=True)
    report.append("## Crash folder: lead times (leave-one-clip-out and in-sample)\n")
    report.append(table(rows))
    full = figures["full graph"]
    params, th = full["in_sample_point"]
    report.append(f"\nIn-sample point: {params}, threshold {th}.")
    report.append(f"Cross-validated verdicts: {full['cv_verdicts']}")

    if not args.no_robustness:
        base = full["in_sample_verdicts"]
        lines = ["\n## Robustness (the in-sample point; verdict = the lead-0.5 s / timely "
                 "outcome per clip)\n", "| transform | verdicts kept | alarms | changed |",
                 "|---|---|---|---|"]
        kept_all = {}
        for name in TRANSFORMS:
            if name == "original":
                continue
            ds = {c.name: front(graph, c, name, cache) for c in clips}
            alarms = {c.name: first_alarm(readout(ds[c.name], **params)[:, 0], th)
                      for c in clips}
            if name == "reversed":
                n = sum(a is not None for a in alarms.values())
                lines.append(f"| reversed (should be quiet) | — | {n} of {len(clips)} alarm "
                             f"| {[k for k, a in alarms.items() if a is not None]} |")
                kept_all[name] = {"alarms": n}
                continue
            scale = {c.name: 2.0 for c in clips} if name == "half_fps" else None
            v = verdicts(clips, alarms, scale)
            same = [c.name for c in clips if _same(base[c.name], v[c.name])]
            changed = {k: (base[k], v[k]) for k in v if k not in same}
            lines.append(f"| {name} | {len(same)} of {len(clips)} | "
                         f"{sum(a is not None for a in alarms.values())} | {changed} |")
            kept_all[name] = {"kept": len(same), "changed": changed}
            print(lines[-1], flush=True)
        report += lines
        figures["robustness"] = kept_all
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "report.md", "\n".join(report) + "\n")
    atomic_write_text(out / "figures.json", json.dumps(figures, indent=1, default=str))
    print("\n".join(report))
    print(f"written {out / 'report.md'} ({time.time() - t0:.0f} s)")


def _same(a, b):
    """The same verdict: both warned at 0.5 s, both timely but late, or the same miss."""
    def cls(x):
        if isinstance(x, float):
            return "warned" if x >= 0.5 else "timely"
        return x
    return cls(a) == cls(b)


if __name__ == "__main__":
    main()
