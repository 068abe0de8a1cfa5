# TPM's sensitivity to its D-layer threshold T_c, the log-compression gain λ and the NMP
# scale β (Table 3.1: T_c = 10, λ = 50, β = 0.25), one parameter at a time, on the thesis'
# synthetic stimuli: looming disks on four backgrounds and white on black (collisions), a
# translating disk and four diverging disks at 10, 20, 30 px/s (no collisions).
#
#   loomgraph sweep examples/sweeps/tpm_sensitivity.yaml --out out/sweeps/tpm_sensitivity
#   loomgraph report out/sweeps/tpm_sensitivity
sweep: 1
name: tpm_sensitivity
description: TPM's D_R, F_A and alarm frame against T_c, λ and β, one at a time.
thesis: |
  Table 3.1 sets T_c = 10, λ = 50 and β = 0.25 ("based on current trials"; β from the
  24° angular threshold of the locust LGMD1, 3.1.3).  With them TPM alarms on every looming
  stimulus (D_R = 1, 3.2.5) and on no translating one (F_A = 0, Table 3.2).  The thesis
  reports no sweep of these parameters: the curves here are measured only.
run: {mode: compiled}
models:
  TPM: {graph: tpm}
parameters:
  - grid: {t_c: [2, 5, 10, 20, 40, 80]}
  - grid: {lam: [10, 25, 50, 100, 200]}
  - grid: {nmp.beta: [0.05, 0.1, 0.25, 0.5, 1.0]}
datasets:
  looming:
    stimulus: looming
    params: {background_lum: [255, 191, 128, 64]}
  white_on_black:
    stimulus: looming
    params: {object_lum: 255, background_lum: 0}
  translating:
    stimulus: translating
  diverging:
    stimulus: diverging
    params: {speed: [10, 20, 30]}
metrics: [d_r, f_a, accuracy, alarm_frame, nmp_max]
record: {curves: [nmp]}
