# The bio-inspired dim-light collision detection model (thesis chapter 6, Fig. 6.1, Table 6.1).
# MODELS.md §5: DLMCE → P_M = 255 · M → E = P_M, D2 (W8, delay 1) → D3 E − 0.3·LI → B2 Σ|S|
#   → B3 exp → B5 (0.7) → B6 (4); B7 on Σ P_M(t−1) / n_cell > 10.
loomgraph: 1
name: dim_light_lgmd
description: DLMCE feeding a four-layer LGMD1 for collision detection in dim light (thesis ch. 6)
fps: 120                    # τ = 8.33 ms (Table 6.1)
size: [96, 128]

params:
  n: 0.4                    # (6.1)
  sigma: 4                  # (6.7) [choice: frame intervals]
  n_f: 3                    # (6.8)
  a: 0.2                    # (6.10)
  m: 3                      # (6.12) [choice]
  t_s: 0.35                 # (6.16)
  w_i: 0.3                  # (6.21)
  beta: 0.25                # (6.23)
  threshold: 0.7            # (6.24)
  n_sp: 4                   # (6.25)
  t_ffi: 10                 # (6.26)

inputs:
  luminance: frame

nodes:
  # ---- DLMCE layer (6.1–6.17), as graphs/dlmce.yaml
  dark_adaptation:
    layer: dark_adaptation_grey
    params: {n: $n}
    inputs:
      luminance: luminance
  constraint:
    layer: spatiotemporal_constraint
    params: {sigma: $sigma, n_f: $n_f, a: $a}
    inputs:
      l_o: dark_adaptation.l_o
  excitation:
    layer: temporal_mean
    params: {m: $m}
    inputs:
      p_o: constraint.p_o
  summation_1:
    layer: spatiotemporal_summation
    params: {threshold: $t_s}
    inputs:
      e: excitation.e
      e_past: {from: excitation.e, delay: 1}
      i_past: {from: excitation.e, delay: 1}
  summation_2:
    layer: spatiotemporal_summation
    params: {threshold: $t_s}
    inputs:
      e: excitation.e
      e_past: {from: excitation.e, delay: 2}
      i_past: {from: excitation.e, delay: 2}
  summation_3:
    layer: spatiotemporal_summation
    params: {threshold: $t_s}
    inputs:
      e: excitation.e
      e_past: {from: excitation.e, delay: 3}
      i_past: {from: excitation.e, delay: 3}
  motion_cues:
    layer: temporal_summation
    inputs:
      s1: summation_1.fired
      s2: summation_2.fired
      s3: summation_3.fired

  # ---- P_M layer (6.18): P_M = 255 · M
  p_m:
    layer: scale
    params: {gain: 255}
    inputs:
      x: motion_cues.m

  # ---- E_M / I_M layer (6.19–6.20): E = P_M; LI = P_M(t − 1) ⊛ W8
  lateral:
    layer: lateral_inhibition
    params: {weights: w8}
    inputs:
      x: {from: p_m.y, delay: 1}

  # ---- S_M layer (6.21): S = E − W_I · LI (signed)
  s_m:
    layer: summation
    params: {w_i: $w_i, rectify: false}
    inputs:
      e: p_m.y
      li: lateral.li

  # ---- LGMD1 cell (6.22–6.23)
  membrane:
    layer: membrane_sum
    inputs:
      x: s_m.s
  nmp:
    layer: nmp
    params: {activation: exponential, beta: $beta}
    inputs:
      mp: membrane.mp

  # ---- FFI cell (6.26): Σ P_M(t − 1) / n_cell > T_FFI suppresses the spike
  ffi:
    layer: feed_forward_inhibition
    params: {threshold: $t_ffi, enabled: true}
    inputs:
      p: {from: p_m.y, delay: 1}

  # ---- spiking and alarm (6.24–6.25)
  spiking:
    layer: spiking
    params: {threshold: $threshold}
    inputs:
      nmp: nmp.nmp
      inhibit: ffi.inhibit
  alarm:
    layer: alarm
    params: {n_sp: $n_sp, n_ts: $n_sp}
    inputs:
      spike: spiking.spike

outputs:
  nmp: nmp.nmp
  spike: spiking.spike
  alarm: alarm.alarm
  mp: membrane.mp
  ffi: ffi.ffi
