# expect: frequency_response.yaml:13:5: error: key 'metrics.m.frequencies': missing: kind frequency_response_error needs frequencies, period, numerator and denominator
# expect: frequency_response.yaml:15:19: error: key 'metrics.p.frequencies': every line is a frequency > 0 Hz
# expect: frequency_response.yaml:15:36: error: key 'metrics.p.period': expected the excitation's period in seconds, > 0
# expect: frequency_response.yaml:15:68: error: key 'metrics.p.denominator': the denominator is zero
# expect: frequency_response.yaml:15:90: error: key 'metrics.p.skip_periods': expected a whole number >= 0
# expect: frequency_response.yaml:16:79: error: key 'metrics.k.period': not used by kind max_abs; it applies to: frequency_response_error
# expect: frequency_response.yaml:18:45: error: key 'plots.b.panel': unknown panel 'nyquist'; valid: magnitude, phase
# expect: frequency_response.yaml:18:35: error: key 'plots.b.metric': no frequency_response_error metric 'k'; did you mean 'm'? valid: m, p
experiment: frequency_response
graph: ../../graphs/cosines.yaml
runs: [{name: a}]
metrics:
  - {name: m, kind: frequency_response_error, topic: /cos/measured, field: position.0, reference: /r}
  - {name: p, kind: frequency_response_error, topic: /cos/measured, field: position.0, reference: /r,
     frequencies: [1, -2], period: 0, numerator: [1], denominator: [0, 0], skip_periods: 1.5}
  - {name: k, kind: max_abs, topic: /cos/measured, field: position.0, period: 2}
plots:
  - {name: b, kind: bode, metric: k, panel: nyquist}
