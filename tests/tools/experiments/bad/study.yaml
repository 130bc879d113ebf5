# expect: study.yaml:18:12: error: key 'sweep.combine': unknown 'cartesian'; valid: product, zip
# expect: study.yaml:20:25: error: key 'sweep.parameters.measured.amplitude': give steps (the number of values, ends included) or step (their spacing), one of them
# expect: study.yaml:21:5: error: key 'sweep.parameters.reference': 'reference': expected a --set key, node.param[.sub] (or definition.key, clock.key; a list element by index: controller.k.0)
# expect: study.yaml:23:12: error: key 'monte_carlo.samples': expected a whole number 1..1000000
# expect: study.yaml:23:3: error: key 'monte_carlo.seed': missing: the seed the samples are drawn with (a whole number >= 0), e.g. seed: 1
# expect: study.yaml:25:21: error: key 'monte_carlo.parameters.slow.amplitude': a relative range ±r needs 0 < r < 1 (100 % or more would reach zero or change the sign)
# expect: study.yaml:26:35: error: key 'monte_carlo.parameters.slow.duration.distribution': unknown distribution 'gamma'; valid: uniform, normal, log_uniform
# expect: study.yaml:27:53: error: key 'monte_carlo.parameters.measured.duration.from': not used by a normal distribution (mean, std or relative)
# expect: study.yaml:28:25: error: key 'monte_carlo.parameters.reference.duration': uniform needs from < to
# expect: study.yaml:32:34: error: key 'plots.b.metric': no metric 'n'; did you mean 'm'? valid: m
# expect: study.yaml:33:52: error: key 'plots.s.parameter': 'slow.amplitud' is not a key of the study; did you mean 'slow.amplitude'? valid: measured.amplitude, slow.amplitude, slow.duration, measured.duration, reference.duration
# expect: study.yaml:33:73: error: key 'plots.s.runs': no run 'x'; did you mean 'a'? valid: a (or all)
experiment: bad_study
graph: ../../graphs/cosines.yaml
runs:
  - {name: a}
sweep:
  combine: cartesian
  parameters:
    measured.amplitude: {from: 0.1, to: 0.3}
    reference: [1, 2]
monte_carlo:
  samples: 2.5
  parameters:
    slow.amplitude: ±150%
    slow.duration: {distribution: gamma, from: 1, to: 2}
    measured.duration: {distribution: normal, from: 1, std: 0.1}
    reference.duration: {distribution: uniform, from: 2, to: 1}
metrics:
  - {name: m, topic: /cos/measured, kind: max_abs, field: position.0}
plots:
  - {name: b, kind: box, metric: n}
  - {name: s, kind: scatter, metric: m, parameter: slow.amplitud, runs: [x]}
