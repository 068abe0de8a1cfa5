# FD-A — convex-hull area ratio of matched SIFT keypoints (thesis 2.2.2.3, §3.2.6;
# MODELS.md §8).  Alarm when the ratio exceeds the empirical value `threshold`.
# `score` is the area ratio new / old (1 = no hull).
loomgraph: 1
name: fd_a
description: FD-A conventional collision detector (SIFT matches, convex-hull area ratio)
fps: 30
size: [96, 128]

inputs:
  luminance: frame

nodes:
  area:
    layer: feature_area
    params: {threshold: 1.2, match_ratio: 0.7, require_growth: true, min_growth: 1.05}
    inputs:
      luminance: luminance
      previous: {from: luminance, delay: 1}

outputs:
  score: area.ratio
  alarm: area.alarm
  matches: area.matches
