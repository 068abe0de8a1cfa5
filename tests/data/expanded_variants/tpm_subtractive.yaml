# TPM with subtractive competition — an improvement for real camera streams, NOT
# the thesis' model.  Identical to tpm.yaml except the competition node:
# MP = [C_max − C_min]+ instead of eq. 3.22's C_max / C_min − 1 when C_min > 1.
# On the real dashcam clips the thesis' ratio keeps MP near zero whenever both
# channels respond (ego-motion), so TPM never alarms; the subtractive form still
# cancels balanced ON/OFF responses (translation) but keeps a dominant channel's
# margin.  See README "Results on real input" for the measured numbers.
# TPM (chapter 3, Fig. 3.1–3.5, Table 3.1), MODELS.md §5:
#   R1 → A1 → per channel: D1 → D2 (RING8, delay 1) → D3 [D − LI]+ → D4
#   → ΣŜ → B1 → B3 exp → B5 (0.7) → B6 (4); B7 optional (off in chapter 3).
loomgraph: 1
name: tpm_subtractive
description: TPM with subtractive ON/OFF competition [C_max - C_min]+ (an improvement, not the thesis)
fps: 30
size: [96, 128]

params:
  t_c: 10          # T_c, the D layer's threshold (Table 3.1)
  lam: 50          # λ of the log compression (Table 3.1)

inputs:
  luminance: frame

nodes:
  photoreceptor:            # R1, eq. 3.1–3.3
    layer: photoreceptor
    params: {alpha: 0.04, n_p: 3}
    inputs:
      luminance: luminance

  on_off:                   # A1, eq. 3.4–3.5
    layer: on_off
    inputs:
      p: photoreceptor.p

  denoise_on:               # D1, eq. 3.6–3.14
    layer: denoise
    params: {delta_c: 0.01, t_c: $t_c}
    inputs:
      e: on_off.on
  denoise_off:
    layer: denoise
    params: {delta_c: 0.01, t_c: $t_c}
    inputs:
      e: on_off.off

  lateral_on:               # D2, eq. 3.15: one-frame delayed, RING8
    layer: lateral_inhibition
    params: {weights: ring8}
    inputs:
      x: {from: denoise_on.d, delay: 1}
  lateral_off:
    layer: lateral_inhibition
    params: {weights: ring8}
    inputs:
      x: {from: denoise_off.d, delay: 1}

  sum_on:                   # D3, eq. 3.16: S = [D_E − LI]+
    layer: summation
    params: {w_i: 1.0, rectify: true}
    inputs:
      e: denoise_on.d
      li: lateral_on.li
  sum_off:
    layer: summation
    params: {w_i: 1.0, rectify: true}
    inputs:
      e: denoise_off.d
      li: lateral_off.li

  compress_on:              # D4, eq. 3.17
    layer: log_compression
    params: {lam: $lam}
    inputs:
      s: sum_on.s
  compress_off:
    layer: log_compression
    params: {lam: $lam}
    inputs:
      s: sum_off.s

  competition:              # B1, eq. 3.18–3.22
    layer: competition
    params: {mode: subtractive, w_min: 1.0}   # the one edit
    inputs:
      on: compress_on.s_hat
      off: compress_off.s_hat

  nmp:                      # B3, eq. 3.23
    layer: nmp
    params: {activation: exponential, beta: 0.25}
    inputs:
      mp: competition.mp

  ffi:                      # B7, eq. 3.26–3.28 (off in the chapter-3 experiments)
    layer: feed_forward_inhibition
    params: {threshold: 10, enabled: false}
    inputs:
      p: {from: photoreceptor.p, delay: 1}

  spiking:                  # B5, eq. 3.24
    layer: spiking
    params: {threshold: 0.7}
    inputs:
      nmp: nmp.nmp
      inhibit: ffi.inhibit

  alarm:                    # B6, eq. 3.25: 4 successive spikes
    layer: alarm
    params: {n_sp: 4, n_ts: 4}
    inputs:
      spike: spiking.spike

outputs:
  nmp: nmp.nmp
  spike: spiking.spike
  alarm: alarm.alarm
  mp: competition.mp
  ss_on: competition.ss_on
  ss_off: competition.ss_off
  ffi: ffi.ffi
