# Dark adaptation — colour low-light image enhancement (thesis chapter 4, eq. 4.1–4.5).
# MODELS.md §5: R3 colour, n = (0.6, 0.5, 0.4); output 255 · I'_c as whole grey levels.
# Runs at the image's own size.  `loomgraph enhance IMAGE --out OUT` uses this graph.
# uint8 in, uint8 out (rgb[u8] ports): two passes over the image's bytes, no float copy;
# the float32 `dark_adaptation` layer gives the same numbers for whole-level images.
loomgraph: 1
name: dark_adaptation
description: bio-inspired dark adaptation of colour images (thesis ch. 4)
fps: 30
size: native

inputs:
  rgb: rgb[u8]              # whole levels 0..255; float images are rounded

nodes:
  dark_adaptation:          # R3: power law → divisive normalisation → adaptive rescaling
    layer: dark_adaptation_u8
    params: {n_r: 0.6, n_g: 0.5, n_b: 0.4}
    inputs:
      rgb: rgb

outputs:
  enhanced: dark_adaptation.enhanced
