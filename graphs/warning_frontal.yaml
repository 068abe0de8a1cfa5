# A collision WARNING from patches that expand uniformly, as a surface facing the camera
# does — NOT the thesis' model (docs/warning.md, "Frontal patches").  At the clips' own
# 240 × 432:
#   scene_cut   a jump of the frame's block means far above its recent level: a new shot
#   looms       Shi–Tomasi corners followed by Lucas–Kanade; in square patches below the sky
#               line, an affine motion over the window fitted by RANSAC; a patch that expands
#               with little deformation is an object facing the camera, with
#               τ = window / ln(its expansion) and its offset at contact m = |ẋ| τ / width;
#               risk = near · on course · steady
#   warn        the warning is on while the risk is above a threshold
loomgraph: 1
name: warning_frontal
description: Patches whose corner tracks expand uniformly, as a surface facing the camera does, each with its time to contact from that expansion; a collision warning with a location (not the thesis)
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
    layer: frontal_looms
    params: {top: 0.45, inlier_px: 1.7, large_patch: 0.2}  # large_patch: chosen on the
                                                          # synthetic tuning half
    inputs:
      luminance: luminance
      cut: scene_cut.cut

  warn:
    layer: spiking
    params: {threshold: 0.4}             # chosen on the synthetic tuning half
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
