# TCM1 — Yue & Rind's LGMD1 model (2006; thesis Fig. 2.6, ref [7], the
# "comparative model 1" of chapter 3).  MODELS.md §5:
#   R2 → E = P, D2 (W8, delay 1) → D3 E − W_I·LI → D5 G → B2 Σ|G|
#   → B3 sigmoid → B5 (0.8) → B6 (4 of 5), B7 on.
# The 2006 paper's values; the authors' MATLAB LGMD.m reading is
# `photoreceptor.n_p: 2, photoreceptor.mu: 0, photoreceptor.start: 2, grouping.c_de: 0.15`
# (docs/fidelity.md).
loomgraph: 1
name: yue_rind_2006
description: Yue & Rind 2006 LGMD1 model with the G layer (TCM1, thesis Fig. 2.6)
fps: 30
size: [96, 128]

params:
  w_i: 0.3         # W_I of the S layer (MODELS.md D3 [choice])

inputs:
  luminance: frame

nodes:
  photoreceptor:            # R2: P = L(t) − L(t−1) + p_1 · P(t−1)
    layer: luminance_change
    params: {n_p: 1, mu: 1, absolute: false}
    inputs:
      luminance: luminance
      p_past: {from: photoreceptor.p, delay: 1}

  lateral:                  # D2: I = P(t−1) ⊛ W8 (E and I cells carry P)
    layer: lateral_inhibition
    params: {weights: w8}
    inputs:
      x: {from: photoreceptor.p, delay: 1}

  summation:                # D3: S = E − W_I · I
    layer: summation
    params: {w_i: $w_i, rectify: false}
    inputs:
      e: photoreceptor.p
      li: lateral.li

  grouping:                 # D5: grouping and decay
    layer: grouping_decay
    params: {delta_c: 0.01, c_omega: 4, c_de: 0.5, t_de: 15}
    inputs:
      s: summation.s

  membrane:                 # B2: MP = Σ |G|
    layer: membrane_sum
    inputs:
      x: grouping.g

  nmp:                      # B3 sigmoid κ = 1 / (1 + exp(−MP / (n_cell · C_sig)))
    layer: nmp
    params: {activation: sigmoid, c_sig: 1}
    inputs:
      mp: membrane.mp

  ffi:                      # B7: Σ |P(t−1)| / n_cell > 10 suppresses the spike
    layer: feed_forward_inhibition
    params: {threshold: 10, enabled: true}
    inputs:
      p: {from: photoreceptor.p, delay: 1}

  spiking:                  # B5: κ > 0.8
    layer: spiking
    params: {threshold: 0.8}
    inputs:
      nmp: nmp.nmp
      inhibit: ffi.inhibit

  alarm:                    # B6: 4 spikes in the last 5 frames
    layer: alarm
    params: {n_sp: 4, n_ts: 5}
    inputs:
      spike: spiking.spike

outputs:
  nmp: nmp.nmp
  spike: spiking.spike
  alarm: alarm.alarm
  mp: membrane.mp
  ffi: ffi.ffi
