"""TPM hand-fused into one Numba function: the yardstick for the framework's overhead.

One ``@njit`` function loops over the frames and, per frame, runs

1. R1, A1 and B7's row sums in one pass over the rows;
2. per channel: the D layer's average ``A = E ⊛ MEAN9`` and its maximum, D2 on
   the previous frame's D, then D1, D3, D4 and B1's row sums in one pass, with
   the logarithm taken only where S > 0;
3. B1, B3, B7, B5 and B6 on the frame's sums.

It keeps only what must outlive a frame (the previous P and D), works on rows
in cache, and uses the same vectorised row primitives as the layers
(``layers/_stencil.py``: the 3×3 correlation, row maxima and the fixed-order
row sums).  It is what one would write by hand for this one model; the graph's
generated loop runs the same arithmetic through general layers, ring buffers
and three row loops.  Every sum is taken in the layers' order, so it gives the
graph's numbers bit for bit (``tests/test_bench.py``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from loomgraph.layers._stencil import correlate3x3_rows, row_abs_sum, row_max, row_sum

from .tpm_params import TPMParams
from .lobula import lgmd_outputs

OUTPUTS = ("nmp", "spike", "alarm", "mp", "ss_on", "ss_off", "ffi")


@njit(cache=True, nogil=True)
def _channel(e, d_old, a, d_now, li, t_c, ring, w_i, rectify, lam, delta_c):
    """D1–D4 of one channel over the frame, given A = E ⊛ MEAN9 in ``a``; returns Σ Ŝ.

    On return ``d_now`` holds D and ``li`` holds Ŝ."""
    h, w = e.shape
    zero = np.float32(0.0)
    peak = np.float32(-np.inf)
    for y in range(h):
        peak = max(peak, row_max(a[y]))
    scale = np.float32(1.0) / (delta_c + peak)
    correlate3x3_rows(d_old, ring, li, 0, h)            # LI = D(t − 1) ⊛ K
    cells = np.empty(w, np.int64)
    wide = np.empty(w, np.float64)
    total = 0.0
    for y in range(h):
        er, ar, dr, sr = e[y], a[y], d_now[y], li[y]
        for x in range(w):                              # D1, D3 (vectorised)
            v = ar[x] * scale * er[x]
            d = v if v >= t_c else zero
            dr[x] = d
            s = d - w_i * sr[x]
            if rectify and s < 0:
                s = zero
            sr[x] = s if s > 0 else zero
        k = 0                                           # the cells with S > 0
        for x in range(w):
            cells[k] = x
            k += sr[x] > 0
        if k:                                           # D4: Ŝ = λ log10(1 + S) there
            for j in range(k):
                x = cells[j]
                sr[x] = lam * math.log10(np.float32(1.0) + sr[x])
            total += row_sum(sr, wide)
    return total


@njit(cache=True, nogil=True)
def run_tpm(frames, weights, mean9, delta_c, t_c, ring, w_i, rectify, lam, mode,
            c_min_floor, w_min, sigmoid, nmp_scale, spike_threshold, n_sp, n_ts, n_cell,
            ffi_threshold, ffi_enabled, nmp_out, spike_out, alarm_out, mp_out, ss_on_out,
            ss_off_out, ffi_out):
    t_len, h, w = frames.shape
    n_p = weights.shape[0]
    zero = np.float32(0.0)
    p_now = np.zeros((h, w), np.float32)
    p_old = np.zeros((h, w), np.float32)              # P(t − 1), 0 before the clip
    d_on_now = np.zeros((h, w), np.float32)
    d_on_old = np.zeros((h, w), np.float32)           # D(t − 1) of each channel
    d_off_now = np.zeros((h, w), np.float32)
    d_off_old = np.zeros((h, w), np.float32)
    on = np.empty((h, w), np.float32)
    off = np.empty((h, w), np.float32)
    a_on = np.empty((h, w), np.float32)
    a_off = np.empty((h, w), np.float32)
    li_on = np.empty((h, w), np.float32)
    li_off = np.empty((h, w), np.float32)
    wide = np.empty(w, np.float64)
    for t in range(t_len):
        n = min(n_p, t)
        # R1, A1 and B7's sum, row by row
        ffi_total = 0.0
        for y in range(h):
            ffi_total += row_abs_sum(p_old[y], wide)
            pr = p_now[y]
            for x in range(w):
                pr[x] = zero
            for k in range(n):
                wk = weights[k]
                l0 = frames[t - k, y]
                l1 = frames[t - k - 1, y]
                for x in range(w):
                    pr[x] += wk * (l0[x] - l1[x])
            onr, offr = on[y], off[y]
            for x in range(w):
                v = pr[x]
                onr[x] = v if v > 0 else zero
                offr[x] = zero if v > 0 else -v
        # D1's average, then D1–D4 and the sums of each channel
        correlate3x3_rows(on, mean9, a_on, 0, h)
        correlate3x3_rows(off, mean9, a_off, 0, h)
        total_on = _channel(on, d_on_old, a_on, d_on_now, li_on, t_c, ring, w_i, rectify, lam,
                            delta_c)
        total_off = _channel(off, d_off_old, a_off, d_off_now, li_off, t_c, ring, w_i, rectify,
                             lam, delta_c)
        # B1, B3, B7, B5, B6
        ss_on_out[t] = total_on
        ss_off_out[t] = total_off
        c_max = max(total_on, total_off)
        c_min = min(total_on, total_off)
        if mode == 1:                                   # sum (the ablation)
            mp = total_on + total_off
        elif mode == 2:                                 # subtractive
            mp = max(c_max - w_min * c_min, 0.0)
        else:                                           # competition (3.22)
            mp = c_max - c_min if c_min <= c_min_floor else c_max / c_min - 1.0
        lgmd_outputs(t, mp, ffi_total, sigmoid, nmp_scale, spike_threshold, n_sp, n_ts, n_cell,
                     ffi_threshold, ffi_enabled, mp_out, nmp_out, ffi_out, spike_out, alarm_out)
        p_now, p_old = p_old, p_now
        d_on_now, d_on_old = d_on_old, d_on_now
        d_off_now, d_off_old = d_off_old, d_off_now


def run(frames: np.ndarray, p: TPMParams) -> dict[str, np.ndarray]:
    """Run TPM over ``frames`` (T, H, W) float32; returns the per-frame scalar outputs."""
    frames = np.ascontiguousarray(frames, np.float32)
    t_len = len(frames)
    out = {name: np.zeros(t_len, bool if name in ("spike", "alarm") else np.float64)
           for name in OUTPUTS}
    run_tpm(frames, p.weights, p.mean9, p.delta_c, p.t_c, p.ring, p.w_i, p.rectify, p.lam,
            p.mode, p.c_min_floor, p.w_min, p.sigmoid, p.nmp_scale, p.spike_threshold, p.n_sp,
            p.n_ts, p.n_cell, p.ffi_threshold, p.ffi_enabled, out["nmp"], out["spike"],
            out["alarm"], out["mp"], out["ss_on"], out["ss_off"], out["ffi"])
    return out
