# TD+BIMEF: temporal differencing |I(t) − I(t−1)| > threshold (thesis 2.5.1, eq. 2.15)
# after the BIMEF low-light enhancer (graphs/enhance_bimef.yaml).
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: td_bimef
description: TD+BIMEF motion cues (thesis ch. 5 baseline)
fps: 120
size: [96, 128]

params:
  threshold: 10.0

inputs:
  rgb: rgb

nodes:
  enhance:                  # BIMEF
    layer: bimef
    params: {mu: 0.5, a: -0.3293, b: 1.1258, lam: 0.5, window: 5, sharpness: 0.001, dark: 0.5, k_max: 7.0, solver: cg, tol: 0.001}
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
