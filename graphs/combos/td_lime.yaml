# TD+LIME: temporal differencing |I(t) − I(t−1)| > threshold (thesis 2.5.1, eq. 2.15)
# after the LIME low-light enhancer (graphs/enhance_lime.yaml).
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: td_lime
description: TD+LIME motion cues (thesis ch. 5 baseline)
fps: 120
size: [96, 128]

params:
  threshold: 10.0

inputs:
  rgb: rgb

nodes:
  enhance:                  # LIME
    layer: lime
    params: {lam: 0.15, sigma: 2.0, gamma: 0.8, strategy: gaussian, eps: 0.001, solver: cg, tol: 0.001}
    inputs:
      rgb: rgb
  grey:                     # the enhanced frame's luma
    layer: luma
    inputs:
      rgb: enhance.enhanced
  cues:                     # temporal differencing, eq. 2.15
    layer: temporal_differencing
    params: {threshold: $threshold}
    inputs:
      luminance: grey.luminance

outputs:
  cue: cues.cue
