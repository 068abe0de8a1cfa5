# BIMEF (Ying, Li & Gao 2017; thesis §4.2.1; MODELS.md §8): the image fused with a synthetic
# exposure from the camera response model, weighted by the smoothed illumination.  μ 0.5, a −0.3293, b 1.1258.
# Runs at the image's own size.  `loomgraph enhance IMAGE --method bimef --out OUT` uses it.
loomgraph: 1
name: enhance_bimef
description: BIMEF camera-response multi-exposure fusion (Ying et al. 2017)
fps: 30
size: native

inputs:
  rgb: rgb

nodes:
  enhance:
    layer: bimef
    params: {mu: 0.5, a: -0.3293, b: 1.1258}
    inputs:
      rgb: rgb

outputs:
  enhanced: enhance.enhanced
