# Leave-one-clip-out cross-validation of the frontal-patch warning (graphs/warning_frontal.yaml)
# from the command line, each fold choosing its alarm threshold by the recall at 0.5 s among
# the thresholds with at most one false alarm on its eleven training clips:
#
#   loomgraph evaluate --cv loo --sweep examples/sweeps/warning_frontal_cv.yaml \
#       --choose recall@0.5 --max-false-alarms 1 --workers 2 --out out/evaluate/warning_frontal_cv
#
# The layer's parameters were chosen on the synthetic tuning half (docs/warning.md); only the
# threshold is chosen here.
sweep: 1
name: warning_frontal_cv
description: Leave-one-clip-out choice of the frontal-patch warning's threshold
models:
  warning_frontal: {graph: warning_frontal, description: the frontal-patch warning}
parameters:
  - grid:
      warn.threshold: [0.2, 0.3, 0.4, 0.5]
    models: [warning_frontal]
datasets:
  clips:
    crash: {}
metrics: [d_r, f_a, balanced_accuracy, alarm_frame, time]
