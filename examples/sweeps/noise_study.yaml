# The thesis' noise study (3.2.3, Fig. 3.9): TPM without G & D layers, with the G layer, and
# with the D layer, on a looming disk plus uniform noise L + k·U(0, 1), k = 0 … 50 step 10
# (eq. 3.31).  Three noise seeds per level.
#
#   loomgraph sweep examples/sweeps/noise_study.yaml --out out/sweeps/noise_study
#   loomgraph report out/sweeps/noise_study
sweep: 1
name: noise_study
description: >
  TPM without G & D, with G (TPM-G) and with D (TPM) on noisy looming, k = 0..50 (Fig. 3.9).
thesis: |
  Fig. 3.9 (b)-(d): the NMP curves of the model with the G layer or with the D layer are more
  consistent across the noise levels k = 0, 10, ..., 50 than those of the model without G & D;
  the model with the D layer alarms earlier than the model with the G layer, which is why
  the thesis adopts D.  Parameters are the same in the three models (Table 3.1).
run: {mode: compiled}          # the graphs' own 96 x 128 px at 30 fps
models:
  without_G_D:
    graph: tpm_no_denoise
    description: TPM without G & D layers (Fig. 3.9 b)
  with_G:
    graph: tpm_g
    description: the initial competition model with G layers (Fig. 3.9 c)
    probes: [group_off.g]
  with_D:
    graph: tpm
    description: TPM with the denoising D layer (Fig. 3.9 d)
    probes: [denoise_off.d]
datasets:
  noise:
    stimulus: noisy_looming
    params: {k: [0, 10, 20, 30, 40, 50]}
    seeds: [0, 1, 2]
metrics: [d_r, alarm_frame, nmp_max, time]
record:
  curves: [nmp]
  probes: [on_off.off]
  probe_frame: peak
