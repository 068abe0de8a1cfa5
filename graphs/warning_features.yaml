# A collision WARNING from sparse feature tracks — NOT the thesis' model (docs/warning.md,
# "A sparse feature-track variant").  At the clips' own 240 × 432:
#   scene_cut   a jump of the frame's block means far above its recent level: a new shot
#   looms       Shi–Tomasi corners followed by Lucas–Kanade; the camera's similarity fitted
#               over them by RANSAC; the points moving against it grouped into objects;
#               per object τ = window / ln(scale of its points over the window)
#               and its offset at contact m = |ẋ| τ / width; risk = near · on course · steady
#   warn        the warning is on while the risk is above a threshold
loomgraph: 1
name: warning_features
description: Objects moving against the camera's fitted motion, from sparse corner tracks, each with its time to contact from the scale change fitted to its points; a collision warning with a location (not the thesis)
fps: 30
size: [240, 432]

inputs:
  luminance: frame

nodes:
  scene_cut:
    layer: scene_cut
    inputs:
      luminance: luminance

  looms:
    layer: feature_looms
    params: {top: 0.45, inlier_px: 1.7} # top: tuned (leave-one-clip-out); inlier_px: chosen on
                                        # the synthetic tuning half (docs/warning.md)
    inputs:
      luminance: luminance
      cut: scene_cut.cut

  warn:
    layer: spiking
    params: {threshold: 0.3}             # tuned
    inputs:
      nmp: looms.risk

outputs:
  risk: looms.risk
  alarm: warn.spike
  ttc: looms.ttc
  miss: looms.miss
  bearing_x: looms.bearing_x
  bearing_y: looms.bearing_y
  cut: scene_cut.cut
roles:
  alarm: alarm
  response: risk
