# OF-E — time to contact from Horn–Schunck flow about the focus of expansion (thesis 2.2.1.2,
# eq. 2.5, §3.2.6; MODELS.md §8).  The FOE is the image centre; collision when
# TTC ∈ (0, 0.04 s).  `score` is the TTC in seconds (+inf: nothing approaches).
loomgraph: 1
name: of_e
description: OF-E conventional collision detector (Horn–Schunck flow, TTC = distance / radial speed)
fps: 30
size: [96, 128]

inputs:
  luminance: frame

nodes:
  flow:                     # Horn–Schunck, eq. 2.1–2.3 (Numba)
    layer: horn_schunck
    params: {alpha: 0.1, iterations: 100}
    inputs:
      luminance: luminance
      previous: {from: luminance, delay: 1}

  contact:                  # eq. 2.5 at every pixel, median over the expanding pixels
    layer: flow_expansion_ttc
    params: {threshold: 0.04, min_speed: 0.05, aggregate: median}
    inputs:
      u: flow.u
      v: flow.v

outputs:
  score: contact.ttc
  alarm: contact.alarm
