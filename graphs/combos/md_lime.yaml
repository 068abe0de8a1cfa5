# MD+LIME: directionally selective motion detector, four DSNNs (thesis 2.5.3)
# after the LIME low-light enhancer (graphs/enhance_lime.yaml).
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: md_lime
description: MD+LIME motion cues (thesis ch. 5 baseline)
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
  change:                   # P = |L(t) − L(t−1)|
    layer: luminance_change
    params: {n_p: 0, absolute: true}
    inputs:
      luminance: grey.luminance
  cues:                     # four direction-selective networks, delayed asymmetric inhibition
    layer: directional_motion
    params: {threshold: $threshold}
    inputs:
      p: change.p
      p_previous: {from: change.p, delay: 1}

outputs:
  cue: cues.cue
