# TD: temporal differencing |I(t) − I(t−1)| > threshold (thesis 2.5.1, eq. 2.15)
# on the raw input.
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: td
description: TD motion cues (thesis ch. 5 baseline)
fps: 120
size: [96, 128]

params:
  threshold: 10.0

inputs:
  luminance: frame

nodes:
  cues:                     # temporal differencing, eq. 2.15
    layer: temporal_differencing
    params: {threshold: $threshold}
    inputs:
      luminance: luminance

outputs:
  cue: cues.cue
