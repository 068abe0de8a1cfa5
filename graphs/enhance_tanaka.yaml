# Tanaka's gradient-based enhancement (Tanaka, Shibata & Okutomi 2019; thesis §4.2.1; MODELS.md §8):
# luminance gradients of dark regions amplified and integrated by a Poisson solve under 0 ≤ Y ≤ 1.
# Runs at the image's own size.  `loomgraph enhance IMAGE --method tanaka --out OUT` uses it.
loomgraph: 1
name: enhance_tanaka
description: Tanaka's gradient-based enhancement (dark gradients amplified, range-constrained Poisson)
fps: 30
size: native

inputs:
  rgb: rgb

nodes:
  enhance:
    layer: tanaka
    params: {gamma: 0.5, sigma: 3.0, max_gain: 4.0, anchor: 0.05}
    inputs:
      rgb: rgb

outputs:
  enhanced: enhance.enhanced
