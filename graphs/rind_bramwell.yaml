# Rind & Bramwell's four-layer LGMD1 network (1996; thesis Fig. 2.4, ref [5]).
# MODELS.md §5:
#   |L(t) − L(t−1)| → E = P, D2 (W8, delay 1) → D3 E − W_I·LI → B2 Σ|S|
#   → B3 exp → B5 (0.7) → B6 (4), B7 on.
loomgraph: 1
name: rind_bramwell
description: Rind & Bramwell's four-layer LGMD1 network (thesis Fig. 2.4)
fps: 30
size: [96, 128]

params:
  w_i: 0.3         # W_I of the S layer (MODELS.md D3 [choice])

inputs:
  luminance: frame

nodes:
  photoreceptor:            # layer 1: P = |L(t) − L(t−1)|, no persistence
    layer: luminance_change
    params: {n_p: 0, absolute: true}
    inputs:
      luminance: luminance

  lateral:                  # layer 2: I = P(t−1) ⊛ W8
    layer: lateral_inhibition
    params: {weights: w8}
    inputs:
      x: {from: photoreceptor.p, delay: 1}

  summation:                # layer 3: S = E − W_I · I
    layer: summation
    params: {w_i: $w_i, rectify: false}
    inputs:
      e: photoreceptor.p
      li: lateral.li

  membrane:                 # layer 4, the LGMD: MP = Σ |S|
    layer: membrane_sum
    inputs:
      x: summation.s

  nmp:                      # B3 exponential, eq. 3.23
    layer: nmp
    params: {activation: exponential, beta: 0.25}
    inputs:
      mp: membrane.mp

  ffi:                      # the F cell: Σ |P(t−1)| / n_cell > 10 suppresses the spike
    layer: feed_forward_inhibition
    params: {threshold: 10, enabled: true}
    inputs:
      p: {from: photoreceptor.p, delay: 1}

  spiking:                  # B5
    layer: spiking
    params: {threshold: 0.7}
    inputs:
      nmp: nmp.nmp
      inhibit: ffi.inhibit

  alarm:                    # B6: 4 successive spikes
    layer: alarm
    params: {n_sp: 4, n_ts: 4}
    inputs:
      spike: spiking.spike

outputs:
  nmp: nmp.nmp
  spike: spiking.spike
  alarm: alarm.alarm
  mp: membrane.mp
  ffi: ffi.ffi
