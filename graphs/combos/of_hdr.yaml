# OF+HDR: optical-flow motion boundaries b^m, b^θ, combined (thesis 2.5.2, eq. 2.16–2.18)
# after the HDR low-light enhancer (graphs/enhance_hdr.yaml).
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: of_hdr
description: OF+HDR motion cues (thesis ch. 5 baseline)
fps: 120
size: [96, 128]

params:
  threshold: 0.5

inputs:
  rgb: rgb

nodes:
  enhance:                  # HDR
    layer: tonemap
    params: {tiles: 4, clip_limit: 0.01, saturation: 1.0}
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
