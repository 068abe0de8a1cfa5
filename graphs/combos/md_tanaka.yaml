# MD+Tanaka's: directionally selective motion detector, four DSNNs (thesis 2.5.3)
# after the Tanaka's low-light enhancer (graphs/enhance_tanaka.yaml).
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: md_tanaka
description: MD+Tanaka's motion cues (thesis ch. 5 baseline)
fps: 120
size: [96, 128]

params:
  threshold: 10.0

inputs:
  rgb: rgb

nodes:
  enhance:                  # Tanaka's
    layer: tanaka
    params: {gamma: 0.5, sigma: 3.0, max_gain: 4.0, anchor: 0.05, iterations: 100}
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
