# OF+CLAHE: optical-flow motion boundaries b^m, b^θ, combined (thesis 2.5.2, eq. 2.16–2.18)
# after the CLAHE low-light enhancer (graphs/enhance_clahe.yaml).
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: of_clahe
description: OF+CLAHE motion cues (thesis ch. 5 baseline)
fps: 120
size: [96, 128]

params:
  threshold: 0.5

inputs:
  rgb: rgb

nodes:
  enhance:                  # CLAHE
    layer: clahe
    params: {clip_limit: 0.03, tiles: 8}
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
