# The experiment runner's test: metrics with closed forms on graphs/cosines.yaml, one run that
# fails (an unknown parameter), and one plot of each kind.
experiment: cosines
description: closed-form metrics for the experiment runner's tests
graph: ../graphs/cosines.yaml
runs:
  - {name: base, paper: {max_err: 0.2}}
  - name: wider
    description: measured amplitude 0.3, so e = 0.2 (1 - cos pi t)
    sets: [measured.amplitude=0.3]
    paper: {max_err: 0.4, early_max: 0.2}
  - {name: broken, sets: [measured.bogus=1]}
metrics:
  - {name: max_err, kind: max_abs_error, topic: /cos/measured, field: position.0, reference: /cos/reference, unit: rad}
  - {name: rms_err, kind: rms_error, topic: /cos/measured, field: position.0, reference: /cos/reference, unit: rad}
  - {name: mean_abs_err, kind: mean_abs_error, topic: /cos/measured, field: position.0, reference: /cos/reference,
     reference_field: position.0, unit: rad}
  - {name: early_max, kind: max_abs_error, topic: /cos/measured, field: position.0, reference: /cos/reference,
     window: {from: 0.0, to: 0.5}, unit: rad}
  - {name: slow_err, kind: max_abs_error, topic: /cos/slow, field: position.0, reference: /cos/reference,
     window: {to: 0.5}, unit: rad}
  - {name: path_1d, kind: max_path_distance, topic: /cos/measured, field: position.0, reference: /cos/reference}
  - {name: path_max, kind: max_path_distance, topic: /cos/measured, fields: [position.0, velocity.0],
     reference: /cos/reference, unit: rad}
  - {name: path_rms, kind: rms_path_distance, topic: /cos/measured, fields: [position.0, velocity.0],
     reference: /cos/reference, window: {to: 0.5}, unit: rad}
  - {name: peak_velocity, kind: max_abs, topic: /cos/reference, fields: [velocity.0], unit: rad/s}
  - {name: lowest, kind: min, topic: /cos/reference, field: position.0, unit: rad}
  - {name: highest, kind: max, topic: /cos/reference, field: position.0, unit: rad}
  - {name: mean_position, kind: mean, topic: /cos/reference, fields: [position.0], unit: rad}
  - {name: reaches_1, kind: any_abs_at_least, topic: /cos/reference, field: position.0, threshold: 0.99}
  - {name: passes_1, kind: any_abs_at_least, topic: /cos/reference, field: position.0, threshold: 1.01}
plots:
  - {name: positions, kind: time, topic: /cos/measured, fields: [position.0], reference: /cos/reference,
     ylabel: angle, unit: rad}
  - {name: error, kind: error, topic: /cos/measured, field: position.0, reference: /cos/reference, runs: all,
     ylabel: error, unit: rad}
  - {name: phase, kind: xy, topic: /cos/measured, x_field: position.0, y_field: velocity.0, runs: [base],
     xlabel: angle, ylabel: velocity}
