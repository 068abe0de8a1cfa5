# OF+Tanaka's: optical-flow motion boundaries b^m, b^θ, combined (thesis 2.5.2, eq. 2.16–2.18)
# after the Tanaka's low-light enhancer (graphs/enhance_tanaka.yaml).
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: of_tanaka
description: OF+Tanaka's motion cues (thesis ch. 5 baseline)
fps: 120
size: [96, 128]

params:
  threshold: 0.5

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
  cues:                     # motion boundaries of the Farnebäck flow, eq. 2.16–2.18
    layer: flow_boundaries
    params: {threshold: $threshold}
    inputs:
      luminance: grey.luminance
      previous: {from: grey.luminance, delay: 1}

outputs:
  cue: cues.cue
