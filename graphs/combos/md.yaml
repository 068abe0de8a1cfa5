# MD: directionally selective motion detector, four DSNNs (thesis 2.5.3)
# on the raw input.
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: md
description: MD motion cues (thesis ch. 5 baseline)
fps: 120
size: [96, 128]

params:
  threshold: 10.0

inputs:
  luminance: frame

nodes:
  change:                   # P = |L(t) − L(t−1)|
    layer: luminance_change
    params: {n_p: 0, absolute: true}
    inputs:
      luminance: luminance
  cues:                     # four direction-selective networks, delayed asymmetric inhibition
    layer: directional_motion
    params: {threshold: $threshold}
    inputs:
      p: change.p
      p_previous: {from: change.p, delay: 1}

outputs:
  cue: cues.cue
