# LIME (Guo, Li & Ling 2017; thesis §4.2.1; MODELS.md §8): illumination max(R,G,B) refined by
# the sped-up weighted solver (scipy.sparse), gamma-corrected, divided out.  λ 0.15, σ 2, γ 0.8.
# Runs at the image's own size.  `loomgraph enhance IMAGE --method lime --out OUT` uses it.
loomgraph: 1
name: enhance_lime
description: LIME illumination-map estimation (Guo et al. 2017)
fps: 30
size: native

inputs:
  rgb: rgb

nodes:
  enhance:
    layer: lime
    params: {lam: 0.15, sigma: 2.0, gamma: 0.8, strategy: gaussian}
    inputs:
      rgb: rgb

outputs:
  enhanced: enhance.enhanced
