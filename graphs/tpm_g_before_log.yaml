# TPM-G with the G layer before the log compression — the other reading of where Fig. 2.8
# puts the G layer ([choice], docs/fidelity.md).  graphs/tpm_g.yaml keeps the MODELS.md
# reading (G after D4); here each channel runs D3 → D5 G → D4:
#   R1 → A1 → per channel: D2 (RING8, delay 1) → D3 [E − LI]+ → D5 → D4 → ΣŜ → B1 → B3 exp
#   → B5 (0.7) → B6 (4).
# `loomgraph show tpm_g_before_log` prints the whole graph.
loomgraph: 1
name: tpm_g_before_log
description: TPM-G with the G layer before the log compression (Fig. 2.8 [choice])
base: tpm_g
edits:
  - connect:                # D3 → D5 G → D4 in each channel, D4 into the competition
      group_on.s: sum_on.s
      group_off.s: sum_off.s
      compress_on.s: group_on.g
      compress_off.s: group_off.g
      competition.on: compress_on.s_hat
      competition.off: compress_off.s_hat
