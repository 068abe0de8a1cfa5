# Leave-one-clip-out cross-validation of the frontal-patch warning and its ablations, one
# stage left out in each (docs/warning.md), each fold choosing the alarm threshold by the
# recall at 0.5 s among the thresholds with at most one false alarm on its eleven
# training clips:
#
#   loomgraph evaluate --cv loo --sweep examples/sweeps/warning_frontal_ablations.yaml \
#       --choose recall@0.5 --max-false-alarms 1 --workers 2 --out out/evaluate/warning_frontal_ablations
sweep: 1
name: warning_frontal_ablations
description: The frontal-patch warning and its ablations, cross-validated on the crash clips
models:
  warning_frontal: {graph: warning_frontal, description: the frontal-patch warning}
  no_deformation_test:
    graph: warning_frontal
    description: any expanding patch counts, however it deforms
    edits: [{set: {looms.max_shear: 10}}]
  one_patch_size:
    graph: warning_frontal
    description: patches of 0.12 frame widths only
    edits: [{set: {looms.large_patch: 0}}]
  no_course_test:
    graph: warning_frontal
    description: no offset-at-contact term
    edits: [{set: {looms.max_miss: 0}}]
  no_steadiness:
    graph: warning_frontal
    description: no time in a risky patch needed
    edits: [{set: {looms.min_age: 0}}]
  restarting_streak:
    graph: warning_frontal
    description: the streak restarts outside a risky patch
    edits: [{set: {looms.streak: restart}}]
parameters:
  - grid:
      warn.threshold: [0.2, 0.3, 0.4, 0.5]
datasets:
  clips:
    crash: {}
metrics: [d_r, f_a, balanced_accuracy, alarm_frame, time]
