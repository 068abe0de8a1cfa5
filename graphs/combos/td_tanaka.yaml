# TD+Tanaka's: temporal differencing |I(t) − I(t−1)| > threshold (thesis 2.5.1, eq. 2.15)
# after the Tanaka's low-light enhancer (graphs/enhance_tanaka.yaml).
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: td_tanaka
description: TD+Tanaka's motion cues (thesis ch. 5 baseline)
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
  cues:                     # temporal differencing, eq. 2.15
    layer: temporal_differencing
    params: {threshold: $threshold}
    inputs:
      luminance: grey.luminance

outputs:
  cue: cues.cue
