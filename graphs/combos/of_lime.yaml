# OF+LIME: optical-flow motion boundaries b^m, b^θ, combined (thesis 2.5.2, eq. 2.16–2.18)
# after the LIME low-light enhancer (graphs/enhance_lime.yaml).
# Thesis 5.2.4, Fig. 5.11, Table 5.2.  Written by `loomgraph combine --all`; do not edit.
loomgraph: 1
name: of_lime
description: OF+LIME motion cues (thesis ch. 5 baseline)
fps: 120
size: [96, 128]

params:
  threshold: 0.5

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
  cues:                     # motion boundaries of the Farnebäck flow, eq. 2.16–2.18
    layer: flow_boundaries
    params: {threshold: $threshold}
    inputs:
      luminance: grey.luminance
      previous: {from: grey.luminance, delay: 1}

outputs:
  cue: cues.cue
