# FD-S — expanding SURF keypoints confirmed by template matching over scales 1.0–1.5
# (thesis 2.2.2.2, §3.2.6; MODELS.md §8).  SURF comes from mahotas; `detector: sift`
# substitutes OpenCV SIFT.  `score` is the mean confirmed expansion ratio (1 = none).
loomgraph: 1
name: fd_s
description: FD-S conventional collision detector (SURF size ratio + template-matching scale check)
fps: 30
size: [96, 128]

inputs:
  luminance: frame

nodes:
  expansion:
    layer: feature_scale
    params: {detector: surf, threshold: 1.2, min_keypoints: 2}
    inputs:
      luminance: luminance
      previous: {from: luminance, delay: 1}

outputs:
  score: expansion.ratio
  alarm: expansion.alarm
  expanding: expansion.expanding
