# The recommended collision detector for real camera video — NOT the thesis' model.
# Built because the thesis' LGMD1 models are no better than chance on real dashcam
# clips (docs/collision.md).  This graph keeps the LGMD's
# readout (a pooled excitation on a leaky membrane, B3 NMP, B5 spiking, B6 alarm) but
# replaces the photoreceptor's frame difference, which ego-motion floods, by a looming cue
# measured on ego-motion-compensated optical flow:
#   scene_cut   a jump of the whole frame (a new shot, or a flash): no flow across it
#   ego_motion  dense DIS flow; a robust similarity fit (the camera's own image motion)
#               is subtracted (only when it rests on texture spread over the frame, not
#               on one object on a plain background); repeated frames are detected and held;
#               texture within 3 noise sigmas of the frame's own sensor noise carries no flow
#   cue         expansion not explained by passing motion: d − |U| / (bearing · σ)
#   adaptation  each pixel's steady cue (road and roadside parallax) adapts away; nothing is
#               reported in the first 0.5 s, while it learns that steady cue
#   membrane    Σ [cue − floor]+ on a leaky membrane, and the time to contact
#   where       the centre of the pooled excitation: where the warning points
#   nmp → spiking → alarm   thesis B3, B5, B6
# The parameters marked "tuned" were chosen by leave-one-clip-out cross-validation with
# examples/sweeps/collision_cv.yaml (docs/collision.md).
loomgraph: 1
name: collision
description: Looming cue on ego-motion-compensated flow with an LGMD readout; the recommended detector for real video (not the thesis)
fps: 30
size: [96, 128]

inputs:
  luminance: frame

nodes:
  scene_cut:
    layer: scene_cut
    params: {statistic: correlation, min_change: 0.15, ratio: 2, min_shot: 0.5}   # docs/robustness.md
    inputs:
      luminance: luminance

  ego_motion:
    layer: ego_motion
    params: {preset: ultrafast, texture_gain: 80, inlier_px: 1.0, iterations: 4, scale_tau: 3,
             support_spread: 0.25, noise_floor: 3}   # tuned: texture_gain; noise_floor: docs/robustness.md
    inputs:
      luminance: luminance
      cut: scene_cut.cut

  cue:
    layer: looming_cue
    params: {sigma: 8, sigma_coarse: 16, bearing: 2.0}
    inputs:
      u: ego_motion.u
      v: ego_motion.v
      weight: ego_motion.weight

  adaptation:
    layer: adaptation
    params: {time_constant: 0.67, warm_up: 0.5}   # tuned: time_constant; warm_up: docs/warning.md
    inputs:
      x: cue.cue
      repeat: ego_motion.repeat

  membrane:
    layer: looming_membrane
    params: {floor: 0.6, membrane_tau: 0.1}
    inputs:
      cue: adaptation.y
      expansion: cue.expansion
      repeat: ego_motion.repeat

  where:                    # the bearing of what the membrane pools (same floor)
    layer: excitation_centre
    params: {floor: 0.6}
    inputs:
      cue: adaptation.y

  nmp:                      # B3, eq. 3.23: NMP = 1 − exp(−MP / (β · n_cell))
    layer: nmp
    params: {activation: exponential, beta: 0.0084}   # tuned
    inputs:
      mp: membrane.mp

  spiking:                  # B5, eq. 3.24
    layer: spiking
    params: {threshold: 0.7}
    inputs:
      nmp: nmp.nmp

  alarm:                    # B6, eq. 3.25
    layer: alarm
    params: {n_sp: 2, n_ts: 3}              # tuned: n_sp (2 spikes within 3 frames)
    inputs:
      spike: spiking.spike

outputs:
  nmp: nmp.nmp
  spike: spiking.spike
  alarm: alarm.alarm
  ttc: membrane.ttc
  mp: membrane.mp
  scale: ego_motion.scale
  bearing_x: where.bearing_x
  bearing_y: where.bearing_y
  cut: scene_cut.cut
