# MD+BIMEF: directionally selective motion detector, four DSNNs (thesis 2.5.3)
# after the BIMEF low-light enhancer (graphs/enhance_bimef.yaml).
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: md_bimef
description: MD+BIMEF motion cues (thesis ch. 5 baseline)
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
