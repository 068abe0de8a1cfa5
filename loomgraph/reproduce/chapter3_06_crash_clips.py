"""The twelve real dashcam crash clips: D_R, F_A, accuracy and balanced accuracy per model.

Not a thesis table: the thesis' own real sequences (Table 3.3) are not public, so chapter 3's
real-data comparison is run on the public crash-clip set in ``../shared/data/crash``
(nine collisions, three near misses or normal driving, 30 fps) under that folder's scoring
rule: a collision clip is detected when the first alarm falls in the second half of the
clip (an earlier alarm is premature and a miss); any alarm on a no-collision clip is a
false alarm (``loomgraph.crash``).  Every model runs at the thesis' 96 × 128 px.
"""

from __future__ import annotations

import numpy as np

from ..crash import Outcome, load_clips, summarize_outcomes
from ..media import open_source
from . import Section, markdown_table
from ._chapter3 import (COLOURS, MODELS, beta_n_cell, figure, frame_text, png, run_model, size,
                        model, spike_threshold, thesis_note)

TITLE = "Real crash clips: D_R, F_A, accuracy and balanced accuracy per model"

#: thesis Table 3.3 (its own real sequences): model -> (D_R, F_A)
THESIS_REAL = {"TPM": (1, 0), "TCM1": (1, 1), "TCM2": (1, 1)}


def _clips(options):
    clips = load_clips(options.crash_dir)
    if options.quick:
        clips = [next(c for c in clips if c.collision), next(c for c in clips if not c.collision)]
    return clips


def _frames(clip, options):
    """The clip decoded once at its native size; each model run resizes it to 96 × 128."""
    source = open_source(clip.path)
    return np.stack(list(source)), source.fps or 30.0


def run(options) -> Section:
    clips = _clips(options)
    models = ["TPM", "TCM1"] if options.quick else list(MODELS)
    outcomes = {label: [] for label in models}
    per_clip, curves = [], {}
    for clip in clips:
        frames, fps = _frames(clip, options)
        row = {"clip": clip.name, "collision": int(clip.collision), "light": clip.light,
               "frames": len(frames), "repeated frames": _repeated_frames(frames)}
        for label in models:
            result = run_model(label, frames, fps, options)
            outcome = Outcome(clip, result.frames, result.alarm_frame)
            outcomes[label].append(outcome)
            nmp = result.outputs["nmp"]
            row[f"{label}"] = f"{frame_text(result.alarm_frame)} {outcome.verdict}"
            row[f"{label} peak NMP"] = float(nmp.max())
            diagnostics = _diagnostics(label, result)
            for key, value in diagnostics.items():
                row[f"{label} {key}"] = value
            curves[(clip.name, label)] = nmp
        per_clip.append(row)

    summary = []
    for label in models:
        s = summarize_outcomes(outcomes[label])
        thesis = THESIS_REAL.get(label)
        premature = sum(o.verdict == "premature" for o in outcomes[label])
        summary.append({"model": label, "TP": s.tp, "FN (of which premature)": f"{s.fn} ({premature})",
                        "FP": s.fp, "TN": s.tn, "D_R": s.d_r, "F_A": s.f_a,
                        "accuracy": s.accuracy, "balanced accuracy": s.balanced_accuracy,
                        "thesis Table 3.3 (own clips) D_R / F_A":
                            f"{thesis[0]} / {thesis[1]}" if thesis else "–"})

    fig = figure(14, 2.0 * ((len(clips) + 3) // 4) + 0.8)
    axes = np.atleast_1d(fig.subplots((len(clips) + 3) // 4, min(4, len(clips)),
                                      squeeze=False)).ravel()
    for ax, clip in zip(axes, clips):
        for label in models:
            nmp = curves[(clip.name, label)]
            ax.plot(np.arange(len(nmp)), nmp, color=COLOURS[label], lw=0.9, label=label)
        ax.axvline(len(curves[(clip.name, models[0])]) / 2, color="k", ls=":", lw=0.7)
        ax.set_title(f"{clip.name} ({'collision' if clip.collision else 'no collision'}, "
                     f"{clip.light})", fontsize=8)
        ax.set_ylim(0, 1.05)
    axes[0].legend(fontsize=6)
    for ax in axes[len(clips):]:
        ax.set_visible(False)
    thesis_note(fig, "Table 3.3 (the thesis' own indoor clips): TPM D_R 1, F_A 0; TCM1 and TCM2 "
                     "D_R 1, F_A 1. The dotted line marks half the clip (the scoring rule).")

    text = [
        f"{len(clips)} clips, {len(models)} models at 96 × 128 px, 30 fps. D_R over the "
        "collision clips, F_A over the no-collision clips, accuracy over all "
        "(eq. 3.32), balanced accuracy = (D_R + 1 − F_A) / 2.",
        "",
        markdown_table(summary),
        "**Per clip** (first alarm frame and verdict; premature = alarm in the first half):",
        "",
        markdown_table(per_clip, ["clip", "collision", "light", "frames", "repeated frames"] + models),
        "**Why the models fail on real clips (as measured):**",
        "",
        *_explanations(per_clip, models, size(options)),
        "",
        "![crash clips measured](crash_clips.png)",
    ]
    return Section("\n".join(text), tables={"crash_clips": summary, "crash_clips_per_clip": per_clip},
                   figures={"crash_clips": png(fig)})


def _repeated_frames(frames) -> int:
    """Frames (nearly) identical to the one before: mean |ΔL| < 0.5 grey levels."""
    grey = frames.astype(np.float32)
    if grey.ndim == 4:
        grey = grey @ np.array([0.299, 0.587, 0.114], dtype=np.float32)
    change = np.abs(np.diff(grey, axis=0)).mean(axis=(1, 2))
    return int(np.count_nonzero(change < 0.5))


def _diagnostics(label, result):
    """The numbers that explain a model's verdict: competition balance, FFI, spiking."""
    out = {"spiking frames": int(np.count_nonzero(result.outputs["spike"]))}
    if "ss_on" in result.outputs:
        c_min = np.minimum(result.outputs["ss_on"], result.outputs["ss_off"])
        c_max = np.maximum(result.outputs["ss_on"], result.outputs["ss_off"])
        out["frames C_min>1"] = int(np.count_nonzero(c_min > 1))
        ratio = c_min[c_max > 0] / c_max[c_max > 0]
        out["median C_min/C_max"] = float(np.median(ratio)) if ratio.size else 0.0
    if "ffi" in result.outputs and _ffi_enabled(label):
        vetoed = result.outputs["ffi"] > 10
        out["FFI-inhibited frames"] = int(np.count_nonzero(vetoed))
        out["FFI-inhibited, last quarter"] = int(np.count_nonzero(vetoed[3 * len(vetoed) // 4:]))
    return out


def _ffi_enabled(label):
    node = model(label).nodes.get("ffi")
    return bool(node is not None and node.params.enabled)


def _explanations(rows, models, frame_size):
    lines = []
    total_frames = sum(r["frames"] for r in rows)
    for label in models:
        early = sum(r[label].endswith("premature") for r in rows)
        missed = sum(r[label].endswith("FN") for r in rows)
        false = sum(r[label].endswith("FP") for r in rows)
        peak = max(r[f"{label} peak NMP"] for r in rows)
        spiking = sum(r[f"{label} spiking frames"] for r in rows) / total_frames
        positions = [int(r[label].split()[0]) / r["frames"] for r in rows
                     if r[label].split()[0] != "–"]
        parts = [f"- **{label}**: {missed} collision clip(s) without any alarm, {early} premature, "
                 f"{false} false alarm(s); largest NMP {peak:.3g}; spikes in {spiking:.0%} of "
                 "all frames" + (f"; first alarms at a median {np.median(positions):.0%} of the "
                                 "clip" if positions else "") + "."]
        if f"{label} frames C_min>1" in rows[0]:
            frac = sum(r[f"{label} frames C_min>1"] for r in rows) / total_frames
            med = float(np.median([r[f"{label} median C_min/C_max"] for r in rows]))
            if frac > 0:
                scale = beta_n_cell(label, frame_size)
                ratio_mp = 1 / med - 1 if med > 0 else float("inf")
                text = (f"ON and OFF are excited together: C_min > 1 in {frac:.0%} of all frames "
                        f"(median C_min/C_max {med:.2f}), where eq. 3.22 takes the ratio branch "
                        f"MP = C_max/C_min − 1 ≈ {ratio_mp:.3g} against β·n_cell = {scale:g}")
                threshold = spike_threshold(label)
                if threshold is not None and peak < threshold:
                    text += f", and the NMP stays below the spike threshold {threshold:g}"
                parts.append(text + ".")
        if f"{label} FFI-inhibited frames" in rows[0]:
            frac = sum(r[f"{label} FFI-inhibited frames"] for r in rows) / total_frames
            last = sum(r[f"{label} FFI-inhibited, last quarter"] for r in rows if r["collision"])
            text = (f"Without competition the whole-field change of a moving camera drives the "
                    f"membrane sum up, and feed-forward inhibition (mean |ΔL| > 10) vetoes only "
                    f"{frac:.0%} of the frames")
            if positions and np.median(positions) < 0.5:
                text += ", so the first alarm comes as soon as the scene moves, long before the " \
                        "collision"
            text += (f"; at the impact itself, FFI vetoes {last} frame(s) in the last quarter of "
                     "the collision clips.")
            parts.append(text)
        if label == "TCM2":
            repeats = sum(r["repeated frames"] for r in rows) / total_frames
            if repeats > 0:
                n_alarm = model(label).nodes["alarm"].params.n_alarm
                parts.append(f"Its alarm needs ≥ {n_alarm:g} spikes accumulated over consecutive "
                             f"spiking frames; {repeats:.0%} of the frames repeat the previous one (as "
                             "encoded in the clips), and each repeat is a spikeless frame that "
                             "resets the count.")
        lines.append(" ".join(parts))
    return lines
