# HDR tone mapping (thesis §4.2.1; MODELS.md §8): MATLAB tonemap's log luminance followed by
# local (CLAHE) histogram equalisation, colour restored by the luminance ratio.
# Runs at the image's own size.  `loomgraph enhance IMAGE --method hdr --out OUT` uses it.
loomgraph: 1
name: enhance_hdr
description: HDR tone mapping as MATLAB tonemap (log luminance + local histogram equalisation)
fps: 30
size: native

inputs:
  rgb: rgb

nodes:
  enhance:
    layer: tonemap
    params: {tiles: 4, clip_limit: 0.01, saturation: 1.0}
    inputs:
      rgb: rgb

outputs:
  enhanced: enhance.enhanced
