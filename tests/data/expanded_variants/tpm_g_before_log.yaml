# TPM-G with the G layer before the log compression — the other reading of where Fig. 2.8
# puts the G layer ([choice], docs/fidelity.md).  graphs/tpm_g.yaml keeps the MODELS.md
# reading (G after D4); here each channel runs D3 → D5 G → D4:
#   R1 → A1 → per channel: D2 (RING8, delay 1) → D3 [E − LI]+ → D5 → D4 → ΣŜ → B1 → B3 exp
#   → B5 (0.7) → B6 (4).
loomgraph: 1
name: tpm_g_before_log
description: TPM-G with the G layer before the log compression (Fig. 2.8 [choice])
fps: 30
size: [96, 128]

params:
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

  lateral_on:               # D2, eq. 3.15: one-frame delayed, RING8
    layer: lateral_inhibition
    params: {weights: ring8}
    inputs:
      x: {from: on_off.on, delay: 1}
  lateral_off:
    layer: lateral_inhibition
    params: {weights: ring8}
    inputs:
      x: {from: on_off.off, delay: 1}

  sum_on:                   # D3, eq. 3.16 with E in place of D_E
    layer: summation
    params: {w_i: 1.0, rectify: true}
    inputs:
      e: on_off.on
      li: lateral_on.li
  sum_off:
    layer: summation
    params: {w_i: 1.0, rectify: true}
    inputs:
      e: on_off.off
      li: lateral_off.li

  compress_on:              # D4, eq. 3.17
    layer: log_compression
    params: {lam: $lam}
    inputs:
      s: group_on.g
  compress_off:
    layer: log_compression
    params: {lam: $lam}
    inputs:
      s: group_off.g

  group_on:                 # D5 G layer (Yue & Rind 2006): grouping and decay
    layer: grouping_decay
    params: {delta_c: 0.01, c_omega: 4, c_de: 0.5, t_de: 15}
    inputs:
      s: sum_on.s
  group_off:
    layer: grouping_decay
    params: {delta_c: 0.01, c_omega: 4, c_de: 0.5, t_de: 15}
    inputs:
      s: sum_off.s

  competition:              # B1, eq. 3.18–3.22
    layer: competition
    params: {mode: competition}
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
