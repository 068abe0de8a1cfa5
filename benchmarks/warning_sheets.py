"""Contact sheets of a collision graph on the crash clips: for each clip the frame at the
first alarm (the warning's bearing marked) and at contact, and the graph's response (its
risk, or its NMP) with the spiking threshold, the contact frame and the lead window
[contact − 2 s, contact − 0.5 s].  The graph needs ``bearing_x`` and ``bearing_y`` outputs
(``warning.yaml``, ``warning_features.yaml`` and ``collision.yaml`` have them).

    python -m loomgraph.benchmarks.warning_sheets --out docs/img/warning/
                                                  [--graph warning] [--clips DIR]
                                                  [--only c01 c29 ...]
                                                  [--set NODE.PARAM=VALUE ...]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import numpy as np

import loomgraph
from loomgraph.thesis.crash import load_clips
from loomgraph.io.inputs import parse_sets
from loomgraph.io.media import open_source


def sheet(clip, result, threshold, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    o = result.outputs
    frames = np.asarray(result.probes["luminance"])
    response = result.roles.get("risk") or result.roles.get("response")
    risk = np.asarray(o[response])
    n = len(risk)
    h, w = frames.shape[1:]
    alarm = result.alarm_frame
    contact = clip.contact_frame
    fig, ax = plt.subplots(1, 3, figsize=(10.5, 2.6), gridspec_kw={"width_ratios": [1, 1, 1.6]})
    shown = [(alarm, "first alarm"), (contact if contact is not None else int(risk.argmax()),
                                      "contact" if contact is not None else "highest risk")]
    for a, (t, label) in zip(ax[:2], shown):
        a.axis("off")
        if t is None:
            a.set_title("no alarm", fontsize=9)
            continue
        t = min(t, n - 1)
        a.imshow(frames[t], cmap="gray", vmin=0, vmax=255)
        bx, by = float(o["bearing_x"][t]), float(o["bearing_y"][t])
        if bx >= 0:
            a.plot(bx * w - 0.5, by * h - 0.5, marker="+", color="red", ms=16, mew=2)
            a.add_patch(plt.Circle((bx * w - 0.5, by * h - 0.5), 0.08 * w, fill=False,
                                   color="red", lw=1.5))
        lead = f", {(contact - t) / 30:+.2f} s" if contact is not None else ""
        ttc = float(o["ttc"][t])
        a.set_title(f"{label}: frame {t}{lead}" + (f"\nttc {ttc:.2f} s" if np.isfinite(ttc)
                                                   else ""), fontsize=8)
    a = ax[2]
    a.plot(risk, color="k", lw=1, label=response)
    a.axhline(threshold, color="tab:orange", ls="--", lw=1, label="threshold")
    if contact is not None:
        a.axvspan(contact - 60, contact - 15, color="tab:green", alpha=0.15,
                  label="warned at ≥ 0.5 s")
        a.axvline(contact, color="tab:red", lw=1, label="contact")
    if alarm is not None:
        a.axvline(alarm, color="tab:blue", lw=1, ls=":", label="first alarm")
    a.set_ylim(0, 1)
    a.set_xlim(0, n - 1)
    a.set_xlabel("frame (30 fps)", fontsize=8)
    a.tick_params(labelsize=7)
    a.legend(fontsize=6, loc="upper left")
    a.set_title(f"{clip.name} ({'collision' if clip.collision else 'no collision'}, "
                f"{clip.light})", fontsize=9)
    fig.tight_layout()
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=60)
    plt.close(fig)
    os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/img/warning")
    ap.add_argument("--graph", default="warning")
    ap.add_argument("--clips", default=None)
    ap.add_argument("--only", nargs="*", help="these clips only (names)")
    ap.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE",
                    help="override a parameter (repeatable), e.g. warn.threshold=0.2")
    args = ap.parse_args(argv)
    graph = loomgraph.load(args.graph)
    overrides = parse_sets(args.set)
    if overrides:
        graph = graph.with_params(overrides)
    spiking = [n for n in graph.nodes.values() if n.layer.name == "spiking"]
    threshold = float(spiking[0].params.threshold)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for clip in load_clips(args.clips):
        if args.only and clip.name not in args.only:
            continue
        result = graph.run(open_source(clip.path), probes=["luminance"])
        path = out / f"{clip.name}.png"
        sheet(clip, result, threshold, path)
        print(f"{clip.name}: first alarm {result.alarm_frame}, contact {clip.contact_frame} "
              f"-> {path}", flush=True)


if __name__ == "__main__":
    main()
