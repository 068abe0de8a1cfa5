# TPM-G — the initial ON/OFF competition model with G layers (thesis Fig. 2.8,
# ref [9]; "with G layer" in Fig. 3.9).  MODELS.md §5: TPM without the denoising
# D1 layers (as tpm_no_denoise.yaml), and a D5 grouping-and-decay G layer after
# D3/D4 in each channel, feeding the competition:
#   R1 → A1 → per channel: D2 (RING8, delay 1) → D3 [E − LI]+ → D4 → D5 G
#   → ΣG → B1 → B3 exp → B5 (0.7) → B6 (4); B7 optional (off in chapter 3).
loomgraph: 1
name: tpm_g
description: initial ON/OFF competition LGMD1 with G layers (Fig. 2.8, Fig. 3.9)
base: tpm
edits:
  - remove: denoise_on
  - remove: denoise_off
  - add: {node: group_on, layer: grouping_decay, inputs: {s: compress_on.s_hat},
          params: {delta_c: 0.01, c_omega: 4, c_de: 0.5, t_de: 15},
          feeds: {competition.on: group_on.g}}
  - add: {node: group_off, layer: grouping_decay, inputs: {s: compress_off.s_hat},
          params: {delta_c: 0.01, c_omega: 4, c_de: 0.5, t_de: 15},
          feeds: {competition.off: group_off.g}}
