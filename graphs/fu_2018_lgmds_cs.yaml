# TCM2 as Fu's own C# code reads it (fuqinbing/LGMD-Plus-and-GAs-Open-Source,
# code/LGMDs.cs, LGMD1 without BANDPASS); graphs/fu_2018.yaml is MODELS.md's reading.
# docs/fidelity.md lists each difference with its line in LGMDs.cs:
#   - D6 spreads a 30/60 ms low-pass of ON/OFF (taps: lowpass) and the OFF channel is
#     inhibited by OFF(t) (off_inhibition: current);
#   - FFI takes the current frame's mean |P|, low-passed with τ = 90 ms, inhibiting at ≥ 10;
#   - a vetoed frame holds K̂ at 0.5 and the next rise starts from κ = 0.5 (adaptation.veto).
# Not reproduced (no effect measured on the synthetic looms): integer Δt, edge-clamped
# borders, ON/OFF cells frozen on a vetoed frame.
# `loomgraph show fu_2018_lgmds_cs` prints the whole graph.
loomgraph: 1
name: fu_2018_lgmds_cs
description: TCM2 as Fu's LGMDs.cs reads it (docs/fidelity.md)
base: fu_2018
edits:
  - set:
      summation.taps: lowpass               # LGMDs.cs Convolve_ST, lines 948–977
      summation.off_inhibition: current
      ffi.tau: 90                           # FFI low-pass τ, ≥ comparison
      ffi.inclusive: true
  - connect:
      ffi.p: photoreceptor.p                # the current frame's P, no delay
      ffi.ffi_past: {from: ffi.ffi, delay: 1}
      adaptation.veto: ffi.inhibit          # a vetoed frame holds K̂ at 0.5
