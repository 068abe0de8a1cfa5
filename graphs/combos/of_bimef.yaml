# OF+BIMEF: optical-flow motion boundaries b^m, b^θ, combined (thesis 2.5.2, eq. 2.16–2.18)
# after the BIMEF low-light enhancer (graphs/enhance_bimef.yaml).
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: of_bimef
description: OF+BIMEF motion cues (thesis ch. 5 baseline)
fps: 120
size: [96, 128]

params:
  threshold: 0.5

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
  cues:                     # motion boundaries of the Farnebäck flow, eq. 2.16–2.18
    layer: flow_boundaries
    params: {threshold: $threshold}
    inputs:
      luminance: grey.luminance
      previous: {from: grey.luminance, delay: 1}

outputs:
  cue: cues.cue
