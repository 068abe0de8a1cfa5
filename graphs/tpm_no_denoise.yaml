# TPM ablation: no denoising D layer (and no G layer): "TPM without G & D" of
# Fig. 3.9.  TPM (graphs/tpm.yaml) with the two denoise nodes removed: their
# consumers (the lateral inhibition, delayed one frame, and the summation) read
# the ON/OFF channels directly.
loomgraph: 1
name: tpm_no_denoise
description: TPM without the denoising D layer (ablation, Fig. 3.9)
base: tpm
edits:
  - remove: denoise_on
  - remove: denoise_off
