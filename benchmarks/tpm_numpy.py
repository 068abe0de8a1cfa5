"""TPM in plain numpy: whole-frame array operations, one frame at a time.

This is the yardstick for "a straightforward vectorised port of the thesis'
MATLAB code": every stage is a numpy expression over the frame, the 3×3
correlations are sums of shifted slices of a zero-padded frame (the same
float32 terms in the same order as the layers), and the per-frame sums use
numpy's own float64 summation.  It computes the graph's numbers to rounding
(``tests/test_bench.py``); it depends on no BLAS call.
"""

from __future__ import annotations

import numpy as np

from .tpm_params import TPMParams

OUTPUTS = ("nmp", "spike", "alarm", "mp", "ss_on", "ss_off", "ffi")


def correlate3x3(src: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Zero-padded 3×3 correlation, term by term in the layers' order."""
    h, w = src.shape
    pad = np.zeros((h + 2, w + 2), np.float32)
    pad[1:-1, 1:-1] = src
    acc = np.zeros((h, w), np.float32)
    for i in range(3):
        for j in range(3):
            acc += pad[i:i + h, j:j + w] * weights[i, j]
    return acc


def run(frames: np.ndarray, p: TPMParams) -> dict[str, np.ndarray]:
    """Run TPM over ``frames`` (T, H, W) float32; returns the per-frame scalar outputs."""
    frames = np.asarray(frames, np.float32)
    t_len, h, w = frames.shape
    out = {name: np.zeros(t_len, bool if name in ("spike", "alarm") else np.float64)
           for name in OUTPUTS}
    n_p = len(p.weights)
    zeros = np.zeros((h, w), np.float32)
    p_prev = zeros
    d_prev = (zeros, zeros)
    for t in range(t_len):
        # R1 (3.1–3.3): P = Σ_k p_k L'(t − k), over the changes that exist
        acc = np.zeros((h, w), np.float32)
        for k in range(min(n_p, t)):
            acc += p.weights[k] * (frames[t - k] - frames[t - k - 1])
        p_now = acc
        # A1 (3.4–3.5)
        channels = (np.maximum(p_now, np.float32(0)), np.maximum(-p_now, np.float32(0)))
        totals = []
        d_now = []
        for e, d_old in zip(channels, d_prev):
            # D1 (3.6–3.14)
            a = correlate3x3(e, p.mean9)
            scale = np.float32(1.0) / (p.delta_c + a.max())
            d = a * scale * e
            d = np.where(d >= p.t_c, d, np.float32(0))
            d_now.append(d)
            # D2 (3.15) on the previous frame's D, D3 (3.16), D4 (3.17)
            s = d - p.w_i * correlate3x3(d_old, p.ring)
            if p.rectify:
                s = np.maximum(s, np.float32(0))
            s_hat = np.zeros_like(s)
            pos = s > 0
            s_hat[pos] = p.lam * np.log10(np.float32(1.0) + s[pos])
            totals.append(float(s_hat.sum(dtype=np.float64)))
        # B1 (3.18–3.22)
        ss_on, ss_off = totals
        c_max, c_min = max(ss_on, ss_off), min(ss_on, ss_off)
        if p.mode == 1:                                 # sum (the ablation)
            mp = ss_on + ss_off
        elif p.mode == 2:                               # subtractive
            mp = max(c_max - p.w_min * c_min, 0.0)
        elif c_min <= p.c_min_floor:
            mp = c_max - c_min
        else:
            mp = c_max / c_min - 1.0
        # B3 (3.23), B7 (3.26–3.28), B5 (3.24), B6 (3.25)
        nmp = 1.0 / (1.0 + np.exp(-mp / p.nmp_scale)) if p.sigmoid else 1.0 - np.exp(-mp / p.nmp_scale)
        ffi = float(np.abs(p_prev).sum(dtype=np.float64)) / p.n_cell
        inhibit = p.ffi_enabled and ffi > p.ffi_threshold
        spike = nmp > p.spike_threshold and not inhibit
        out["spike"][t] = spike
        out["alarm"][t] = out["spike"][max(0, t - p.n_ts + 1):t + 1].sum() >= p.n_sp
        out["nmp"][t], out["mp"][t], out["ffi"][t] = nmp, mp, ffi
        out["ss_on"][t], out["ss_off"][t] = ss_on, ss_off
        p_prev = p_now
        d_prev = tuple(d_now)
    return out
