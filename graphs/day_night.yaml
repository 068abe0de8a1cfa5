# Day/night collision detection (thesis 7.2, future work; MODELS.md §5).
# Every frame goes through both models: TPM (graphs/tpm.yaml, the day_* nodes) and the
# dim-light LGMD1 model (graphs/dim_light_lgmd.yaml, the night_* nodes).  The frame's mean
# luminance drives a hysteresis gate: day once it reaches `day_above`, night once it falls to
# `night_below`, unchanged in between, so the choice does not flicker.  Generic switch layers
# route the selected model's NMP and spike to the outputs; one B6 alarm counts the routed
# spikes.  Both chains run all the time, so the one switched in is already adapted.
loomgraph: 1
name: day_night
description: TPM by day, the dim-light LGMD1 model by night, switched by mean luminance with hysteresis
fps: 30
size: [96, 128]

params:
  night_below: 20           # mean grey level at or below which the gate switches to night
  day_above: 40             # mean grey level at or above which it switches back to day
  # TPM (Table 3.1)
  t_c: 10
  lam: 50
  # dim-light model (Table 6.1)
  n: 0.4
  sigma: 4
  n_f: 3
  a: 0.2
  m: 3
  t_s: 0.35
  w_i: 0.3
  beta: 0.25
  threshold: 0.7
  n_sp: 4
  t_ffi: 10

inputs:
  luminance: frame

nodes:
  # ================= the gate
  brightness:               # mean luminance of the frame
    layer: frame_mean
    inputs:
      x: luminance
  daylight:                 # true by day; keeps its state between the two thresholds
    layer: hysteresis
    params: {lower: $night_below, upper: $day_above}
    inputs:
      x: brightness.mean
      previous: {from: daylight.state, delay: 1}

  # ================= TPM, as graphs/tpm.yaml
  day_photoreceptor:        # R1, eq. 3.1–3.3
    layer: photoreceptor
    params: {alpha: 0.04, n_p: 3}
    inputs:
      luminance: luminance

  day_on_off:               # A1, eq. 3.4–3.5
    layer: on_off
    inputs:
      p: day_photoreceptor.p

  day_denoise_on:           # D1, eq. 3.6–3.14
    layer: denoise
    params: {delta_c: 0.01, t_c: $t_c}
    inputs:
      e: day_on_off.on
  day_denoise_off:
    layer: denoise
    params: {delta_c: 0.01, t_c: $t_c}
    inputs:
      e: day_on_off.off

  day_lateral_on:           # D2, eq. 3.15: one-frame delayed, RING8
    layer: lateral_inhibition
    params: {weights: ring8}
    inputs:
      x: {from: day_denoise_on.d, delay: 1}
  day_lateral_off:
    layer: lateral_inhibition
    params: {weights: ring8}
    inputs:
      x: {from: day_denoise_off.d, delay: 1}

  day_sum_on:               # D3, eq. 3.16: S = [D_E − LI]+
    layer: summation
    params: {w_i: 1.0, rectify: true}
    inputs:
      e: day_denoise_on.d
      li: day_lateral_on.li
  day_sum_off:
    layer: summation
    params: {w_i: 1.0, rectify: true}
    inputs:
      e: day_denoise_off.d
      li: day_lateral_off.li

  day_compress_on:          # D4, eq. 3.17
    layer: log_compression
    params: {lam: $lam}
    inputs:
      s: day_sum_on.s
  day_compress_off:
    layer: log_compression
    params: {lam: $lam}
    inputs:
      s: day_sum_off.s

  day_competition:          # B1, eq. 3.18–3.22
    layer: competition
    params: {mode: competition}
    inputs:
      on: day_compress_on.s_hat
      off: day_compress_off.s_hat

  day_nmp:                  # B3, eq. 3.23
    layer: nmp
    params: {activation: exponential, beta: 0.25}
    inputs:
      mp: day_competition.mp

  day_ffi:                  # B7, eq. 3.26–3.28 (off in the chapter-3 experiments)
    layer: feed_forward_inhibition
    params: {threshold: 10, enabled: false}
    inputs:
      p: {from: day_photoreceptor.p, delay: 1}

  day_spiking:              # B5, eq. 3.24
    layer: spiking
    params: {threshold: 0.7}
    inputs:
      nmp: day_nmp.nmp
      inhibit: day_ffi.inhibit

  day_alarm:                # B6, eq. 3.25: 4 successive spikes
    layer: alarm
    params: {n_sp: 4, n_ts: 4}
    inputs:
      spike: day_spiking.spike

  # ================= the dim-light model, as graphs/dim_light_lgmd.yaml
  # ---- DLMCE layer (6.1–6.17), as graphs/dlmce.yaml
  night_dark_adaptation:
    layer: dark_adaptation_grey
    params: {n: $n}
    inputs:
      luminance: luminance
  night_constraint:
    layer: spatiotemporal_constraint
    params: {sigma: $sigma, n_f: $n_f, a: $a}
    inputs:
      l_o: night_dark_adaptation.l_o
  night_excitation:
    layer: temporal_mean
    params: {m: $m}
    inputs:
      p_o: night_constraint.p_o
  night_summation_1:
    layer: spatiotemporal_summation
    params: {threshold: $t_s}
    inputs:
      e: night_excitation.e
      e_past: {from: night_excitation.e, delay: 1}
      i_past: {from: night_excitation.e, delay: 1}
  night_summation_2:
    layer: spatiotemporal_summation
    params: {threshold: $t_s}
    inputs:
      e: night_excitation.e
      e_past: {from: night_excitation.e, delay: 2}
      i_past: {from: night_excitation.e, delay: 2}
  night_summation_3:
    layer: spatiotemporal_summation
    params: {threshold: $t_s}
    inputs:
      e: night_excitation.e
      e_past: {from: night_excitation.e, delay: 3}
      i_past: {from: night_excitation.e, delay: 3}
  night_motion_cues:
    layer: temporal_summation
    inputs:
      s1: night_summation_1.fired
      s2: night_summation_2.fired
      s3: night_summation_3.fired

  # ---- P_M layer (6.18): P_M = 255 · M
  night_p_m:
    layer: scale
    params: {gain: 255}
    inputs:
      x: night_motion_cues.m

  # ---- E_M / I_M layer (6.19–6.20): E = P_M; LI = P_M(t − 1) ⊛ W8
  night_lateral:
    layer: lateral_inhibition
    params: {weights: w8}
    inputs:
      x: {from: night_p_m.y, delay: 1}

  # ---- S_M layer (6.21): S = E − W_I · LI (signed)
  night_s_m:
    layer: summation
    params: {w_i: $w_i, rectify: false}
    inputs:
      e: night_p_m.y
      li: night_lateral.li

  # ---- LGMD1 cell (6.22–6.23)
  night_membrane:
    layer: membrane_sum
    inputs:
      x: night_s_m.s
  night_nmp:
    layer: nmp
    params: {activation: exponential, beta: $beta}
    inputs:
      mp: night_membrane.mp

  # ---- FFI cell (6.26): Σ P_M(t − 1) / n_cell > T_FFI suppresses the spike
  night_ffi:
    layer: feed_forward_inhibition
    params: {threshold: $t_ffi, enabled: true}
    inputs:
      p: {from: night_p_m.y, delay: 1}

  # ---- spiking and alarm (6.24–6.25)
  night_spiking:
    layer: spiking
    params: {threshold: $threshold}
    inputs:
      nmp: night_nmp.nmp
      inhibit: night_ffi.inhibit
  night_alarm:
    layer: alarm
    params: {n_sp: $n_sp, n_ts: $n_sp}
    inputs:
      spike: night_spiking.spike

  # ================= routing: TPM by day, the dim-light model by night
  nmp:
    layer: switch_scalar
    inputs:
      select: daylight.state
      a: day_nmp.nmp
      b: night_nmp.nmp
  spike:
    layer: switch_flag
    inputs:
      select: daylight.state
      a: day_spiking.spike
      b: night_spiking.spike
  alarm:                    # B6 on the routed spikes: 4 successive spikes
    layer: alarm
    params: {n_sp: 4, n_ts: 4}
    inputs:
      spike: spike.out

outputs:
  nmp: nmp.out
  spike: spike.out
  alarm: alarm.alarm
  daylight: daylight.state
  brightness: brightness.mean
  day_nmp: day_nmp.nmp
  night_nmp: night_nmp.nmp
