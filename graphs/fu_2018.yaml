# TCM2 — Fu et al.'s ON/OFF LGMD1 model with spike-frequency adaptation (2018;
# thesis Fig. 2.7, ref [8], the "comparative model 2" of chapter 3).
# MODELS.md §5:
#   R1 (n_p = 1, the plain change) → A2 → D6 → B2 Σ|G| → B3 sigmoid → B4 SFA
#   → spikes → B6 (Fu: accumulated count ≥ 5, reset by a spikeless frame), B7 on.
# The authors' C# reading (LGMDs.cs) is `summation.taps: lowpass` and
# `summation.off_inhibition: current`; docs/fidelity.md measures both readings.
loomgraph: 1
name: fu_2018
description: Fu et al. 2018 ON/OFF LGMD1 model with spike-frequency adaptation (TCM2, Fig. 2.7)
fps: 30
size: [96, 128]

inputs:
  luminance: frame

nodes:
  photoreceptor:            # R1 with n_p = 1: P = L(t) − L(t−1)
    layer: photoreceptor
    params: {alpha: 0.04, n_p: 1}
    inputs:
      luminance: luminance

  on_off:                   # A2: ON/OFF with a residual d of the last frame
    layer: fu_on_off
    params: {c: 0.1, d: 0.1}
    inputs:
      p: photoreceptor.p
      on_past: {from: on_off.on, delay: 1}
      off_past: {from: on_off.off, delay: 1}

  summation:                # D6: S_on, S_off, S = θ·(…) kept where ≥ 30, G = S ⊛ MEAN9
    layer: fu_summation
    params: {w_on: 0.5, w_off: 1.0, theta1: 1, theta2: 1, theta3: 0, threshold: 30}
    inputs:
      on: on_off.on
      on_past: {from: on_off.on, delay: 1}
      off: on_off.off
      off_past: {from: on_off.off, delay: 1}

  membrane:                 # B2: MP = Σ |G|
    layer: membrane_sum
    inputs:
      x: summation.g

  nmp:                      # B3 sigmoid κ
    layer: nmp
    params: {activation: sigmoid, c_sig: 1}
    inputs:
      mp: membrane.mp

  adaptation:               # B4: spike-frequency adaptation, τ = 800 ms
    layer: spike_frequency_adaptation
    params: {tau: 800, t_sfa: 0.003, floor: 0.5}
    inputs:
      kappa: nmp.nmp
      k_past: {from: adaptation.k_hat, delay: 1}

  ffi:                      # B7: Σ |P(t−1)| / n_cell > 10 suppresses the spikes
    layer: feed_forward_inhibition
    params: {threshold: 10, enabled: true}
    inputs:
      p: {from: photoreceptor.p, delay: 1}

  alarm:                    # spikes floor(exp(4 (K̂ − 0.78))); alarm at ≥ 5 accumulated
    layer: fu_alarm
    params: {gain: 4, offset: 0.78, n_alarm: 5}
    inputs:
      k_hat: adaptation.k_hat
      inhibit: ffi.inhibit

outputs:
  nmp: nmp.nmp
  spike: alarm.spike
  alarm: alarm.alarm
  k_hat: adaptation.k_hat
  spikes: alarm.spikes
  count: alarm.count
  mp: membrane.mp
  ffi: ffi.ffi
