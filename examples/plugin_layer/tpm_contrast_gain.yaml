# Example: TPM with a plugin layer inserted after the photoreceptors.
# Needs `pip install -e examples/plugin_layer`.
loomgraph: 1
name: tpm_contrast_gain
description: TPM with the example contrast_gain plugin layer after the photoreceptors
base: tpm
edits:
  - add: {node: gain, layer: contrast_gain, params: {sigma: 5},
          inputs: {x: photoreceptor.p}, feeds: {on_off.p: gain.y}}
