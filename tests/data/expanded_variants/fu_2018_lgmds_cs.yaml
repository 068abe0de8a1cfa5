# TCM2 as Fu's own C# code reads it (fuqinbing/LGMD-Plus-and-GAs-Open-Source,
# code/LGMDs.cs, LGMD1 without BANDPASS); graphs/fu_2018.yaml is MODELS.md's reading.
# docs/fidelity.md lists each difference with its line in LGMDs.cs:
#   - D6 spreads a 30/60 ms low-pass of ON/OFF (taps: lowpass) and the OFF channel is
#     inhibited by OFF(t) (off_inhibition: current);
#   - FFI takes the current frame's mean |P|, low-passed with τ = 90 ms, inhibiting at ≥ 10;
#   - a vetoed frame holds K̂ at 0.5 and the next rise starts from κ = 0.5 (adaptation.veto).
# Not reproduced (no effect measured on the synthetic looms): integer Δt, edge-clamped
# borders, ON/OFF cells frozen on a vetoed frame.
loomgraph: 1
name: fu_2018_lgmds_cs
description: TCM2 as Fu's LGMDs.cs reads it (docs/fidelity.md)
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
    params: {w_on: 0.5, w_off: 1.0, theta1: 1, theta2: 1, theta3: 0, threshold: 30, taps: lowpass, off_inhibition: current}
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

  adaptation:               # B4: spike-frequency adaptation, τ = 800 ms; a vetoed frame holds K̂ at 0.5
    layer: spike_frequency_adaptation
    params: {tau: 800, t_sfa: 0.003, floor: 0.5}
    inputs:
      kappa: nmp.nmp
      k_past: {from: adaptation.k_hat, delay: 1}
      veto: ffi.inhibit

  ffi:                      # B7 as LGMDs.cs: low-passed Σ |P(t)| / n_cell ≥ 10 vetoes the frame
    layer: feed_forward_inhibition
    params: {threshold: 10, enabled: true, tau: 90, inclusive: true}
    inputs:
      p: photoreceptor.p
      ffi_past: {from: ffi.ffi, delay: 1}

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
