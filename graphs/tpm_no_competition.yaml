# TPM ablation: no ON/OFF competition.  TPM (graphs/tpm.yaml) with the competition
# node summing the two channels (MP = SS_on + SS_off, MODELS.md B1), which shows
# that competition is what rejects translating objects (Fig. 3.9).
# `loomgraph show tpm_no_competition` prints the whole graph.
loomgraph: 1
name: tpm_no_competition
description: TPM with the ON/OFF competition replaced by a sum (ablation)
base: tpm
edits:
  - set: {competition.mode: sum}
