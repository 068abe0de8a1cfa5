# CLAHE low-light enhancement (thesis 2.4.1.3, §4.2.1; MODELS.md §8): contrast-limited adaptive
# histogram equalisation of the L channel of CIE LAB, as MATLAB adapthisteq with its defaults.
# Runs at the image's own size.  `loomgraph enhance IMAGE --method clahe --out OUT` uses it.
loomgraph: 1
name: enhance_clahe
description: CLAHE on the L channel of LAB (MATLAB adapthisteq on L)
fps: 30
size: native

inputs:
  rgb: rgb

nodes:
  enhance:
    layer: clahe
    params: {clip_limit: 0.01, tiles: 8}
    inputs:
      rgb: rgb

outputs:
  enhanced: enhance.enhanced
