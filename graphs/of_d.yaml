# OF-D — time to contact from the divergence of FAST corners tracked by pyramidal
# Lucas–Kanade (thesis 2.2.1.3, eq. 2.6–2.7, §3.2.6; MODELS.md §8).  TTC = 2 / D;
# collision when TTC ∈ (0, 0.04 s).  `score` is the TTC in seconds (+inf: not expanding).
loomgraph: 1
name: of_d
description: OF-D conventional collision detector (FAST + Lucas–Kanade divergence, TTC = 2 / D)
fps: 30
size: [96, 128]

inputs:
  luminance: frame

nodes:
  divergence:               # OpenCV FAST + calcOpticalFlowPyrLK (a library-calling layer)
    layer: corner_divergence
    params: {threshold: 0.04, fast_threshold: 20, max_corners: 200, window: 15, levels: 3}
    inputs:
      luminance: luminance
      previous: {from: luminance, delay: 1}

outputs:
  score: divergence.ttc
  alarm: divergence.alarm
  divergence: divergence.divergence
  corners: divergence.corners
