# A Monte Carlo study on graphs/cosines.yaml for the study tests: the measured cosine's amplitude
# a is drawn uniformly within ±20 % of its nominal 0.4, the same draws for both cases, so every
# run's max_err is 2 |A - a| in closed form (A = 0.5, or 0.6 in the second case).
experiment: cosines_study
graph: ../graphs/cosines.yaml
runs:
  - {name: base}
  - {name: taller, description: reference amplitude 0.6, sets: [reference.amplitude=0.6]}
monte_carlo:
  samples: 8
  seed: 11
  parameters:
    measured.amplitude: ±20%
metrics:
  - {name: max_err, kind: max_abs_error, topic: /cos/measured, field: position.0, reference: /cos/reference, unit: rad}
  - {name: lowest, kind: min, topic: /cos/measured, field: position.0, unit: rad}
plots:
  - {name: box_max_err, kind: box, metric: max_err}
  - {name: max_err_vs_a, kind: scatter, metric: max_err, parameter: measured.amplitude}
