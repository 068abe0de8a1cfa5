# Leave-one-clip-out cross-validation of the sparse warning (graphs/warning_features.yaml)
# from the command line, each fold choosing its point by the recall at 0.5 s among the points
# with at most one false alarm on its eleven training clips:
#
#   loomgraph evaluate --cv loo --sweep examples/sweeps/warning_features_cv.yaml \
#       --choose recall@0.5 --max-false-alarms 1 --workers 2 --out out/evaluate/warning_features_cv
#
# A small grid, so that the whole run takes minutes: the RANSAC inlier distance (1.7 px was
# chosen on the synthetic tuning half) and the alarm threshold.  The finer grid over the
# layer's min_age and top, with the thresholds 0.30 ... 0.90 and the ablations, is run by
# `python -m loomgraph.benchmarks.warning_cv --features`, which caches the front end
# (docs/warning.md).
sweep: 1
name: warning_features_cv
description: Leave-one-clip-out choice of the sparse warning's inlier distance and threshold
models:
  warning_features: {graph: warning_features, description: the sparse feature-track warning}
parameters:
  - grid:
      looms.inlier_px: [1.0, 1.7]
      warn.threshold: [0.3, 0.4]
    models: [warning_features]
datasets:
  clips:
    crash: {}
metrics: [d_r, f_a, balanced_accuracy, alarm_frame, time]
