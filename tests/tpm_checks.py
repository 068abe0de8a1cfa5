"""The behaviour checks of TPM (MODELS.md §6), as functions of a graph, shared by
tests/test_tpm_behaviour.py (on graphs/tpm.yaml) and tests/test_tpm_mutations.py (on
mutated copies of it).  Each raises AssertionError with its margin in the message.

``spec_tpm_nmp`` is an independent numpy reading of MODELS.md's TPM (R1 → A1 → D1 → D2
RING8, delay 1 → D3 → D4 → B1 → B3), written from the spec, not from the layers."""

import numpy as np

from loomgraph.stimuli import generate
from loomgraph.stimuli.events import BACKGROUNDS, looming_event, translating_event

MEAN9 = np.full((3, 3), 1 / 9)
RING8 = np.array([[1, 1, 1], [1, 0, 1], [1, 1, 1]]) / 8
LEADING = 5          # the stimuli's static leading frames


def _correlate(x, kernel):
    padded, (h, w) = np.pad(x, 1), x.shape
    return sum(kernel[i, j] * padded[i:i + h, j:j + w] for i in range(3) for j in range(3))


def spec_tpm_nmp(frames, fps=30.0, n_p=3, alpha=0.04, t_c=10.0, lam=50.0, beta=0.25, dc=0.01):
    """NMP(t) of TPM by MODELS.md, in float64."""
    lum = np.asarray(frames, np.float64)
    change = np.diff(lum, axis=0, prepend=lum[:1])                   # L'(0) = 0
    weights = np.exp(-alpha * np.arange(n_p) * 1000.0 / fps)
    past = {"on": np.zeros(lum.shape[1:]), "off": np.zeros(lum.shape[1:])}
    nmp = []
    for t in range(len(lum)):
        p = sum(weights[k] * change[t - k] for k in range(n_p) if t >= k) / weights.sum()
        sums = {}
        for channel, e in (("on", np.maximum(p, 0)), ("off", np.maximum(-p, 0))):
            a = _correlate(e, MEAN9)
            d = a / (dc + a.max()) * e
            d = np.where(d >= t_c, d, 0.0)
            s = np.maximum(d - _correlate(past[channel], RING8), 0.0)
            past[channel] = d
            sums[channel] = float((lam * np.log10(1 + s)).sum())
        c_max, c_min = max(sums.values()), min(sums.values())
        mp = c_max - c_min if c_min <= 1 else c_max / c_min - 1
        nmp.append(1 - np.exp(-mp / (beta * lum.shape[1] * lum.shape[2])))
    return np.array(nmp)


def looming_overrides(background, polarity="dark", speed=20):
    dark = looming_event(speed, background).overrides
    if polarity == "dark":
        return dark
    return {**dark, "object_lum": 255, "background_lum": 255 - dark["background_lum"]}


def check_alarms_on_looming(graph, background, polarity="dark", speed=20):
    """Table 3.2: an alarm while the disk grows; returns the margin in frames."""
    overrides = looming_overrides(background, polarity, speed)
    result = graph.run(generate("looming", overrides), fps=30)
    last = LEADING + max(2, round(30 * overrides["approach_time"])) - 1
    assert result.alarm_frame is not None and LEADING <= result.alarm_frame <= last, (
        f"alarm {result.alarm_frame}, growth frames {LEADING}..{last}, "
        f"peak NMP {result.outputs['nmp'].max():.4f}")
    return last - result.alarm_frame


def longest_spike_run(spikes):
    best = run = 0
    for s in spikes:
        run = run + 1 if s else 0
        best = max(best, run)
    return best


def check_no_alarm(graph, stimulus, overrides, fps=30):
    """No alarm; returns the margin in spikes (n_sp minus the longest run of spikes)."""
    result = graph.run(generate(stimulus, overrides, fps=fps), fps=fps)
    n_sp = graph.nodes["alarm"].params.n_sp
    run = longest_spike_run(result.outputs["spike"])
    assert result.alarm_frame is None, (
        f"alarm at {result.alarm_frame}; longest spike run {run} of n_sp = {n_sp}")
    return n_sp - run


def check_no_spike(graph, stimulus, overrides, fps=30):
    """No spike at all; returns the margin T_s − peak NMP."""
    result = graph.run(generate(stimulus, overrides, fps=fps), fps=fps)
    threshold = graph.nodes["spiking"].params.threshold
    peak = float(result.outputs["nmp"].max())
    assert not result.outputs["spike"].any(), f"peak NMP {peak:.4f} ≥ T_s {threshold:g}"
    return threshold - peak


def check_nmp_follows_the_spec(graph, stimulus, overrides, tolerance=1e-6):
    """The NMP curve (Fig. 3.12's ordinate) equals MODELS.md's reading to float rounding."""
    frames = generate(stimulus, overrides)
    nmp = graph.run(frames, fps=30).outputs["nmp"]
    gap = float(np.abs(nmp - spec_tpm_nmp(frames)).max())
    assert gap <= tolerance, f"largest NMP difference from MODELS.md {gap:.3g}"
    return tolerance - gap


#: name → check(graph), the cheap set run on every mutation
BEHAVIOUR = {
    **{f"looming dark, I_b {b:g}": (lambda g, b=b: check_alarms_on_looming(g, b))
       for b in BACKGROUNDS},
    "looming light on black": lambda g: check_alarms_on_looming(g, 1.0, "light"),
    **{f"translating {s} px/s": (lambda g, s=s: check_no_alarm(g, "translating",
                                                               {"diameter": 20, "speed": s}))
       for s in (10, 20, 30)},
    "diverging 30 px/s": lambda g: check_no_alarm(g, "diverging",
                                                  {"count": 4, "diameter": 5, "speed": 30}),
    "grating 20 cycles, 10 Hz": lambda g: check_no_spike(
        g, "grating", {"spatial_frequency": 20, "temporal_frequency": 10}),
    "noise k = 10 keeps the alarm": lambda g: check_alarms_on_noisy_looming(g, 10),
    "NMP curve, looming": lambda g: check_nmp_follows_the_spec(g, "looming", {}),
    "NMP curve, looming on 64": lambda g: check_nmp_follows_the_spec(
        g, "looming", {"background_lum": 64}),
    "NMP curve, translating 20 px/s": lambda g: check_nmp_follows_the_spec(
        g, "translating", translating_event(20).overrides),
}


def check_alarms_on_noisy_looming(graph, k):
    """Fig. 3.9: with the D layer the alarm survives noise of k = 10 at the clean frame."""
    clean = graph.run(generate("noisy_looming", {"k": 0}), fps=30).alarm_frame
    noisy = graph.run(generate("noisy_looming", {"k": k}), fps=30).alarm_frame
    assert clean is not None and noisy == clean, f"clean alarm {clean}, k = {k}: {noisy}"
    return 0
