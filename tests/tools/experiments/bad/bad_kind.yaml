# expect: bad_kind.yaml:8:43: error: key 'metrics.m.kind': unknown metric kind 'rms_eror'; did you mean 'rms_error'? valid: max_abs_error, rms_error, mean_abs_error, max_abs, min, max, mean, any_abs_at_least
# expect: bad_kind.yaml:10:36: error: key 'plots.p.kind': unknown plot kind 'line'; did you mean 'time'? valid: time, error, xy
experiment: bad_kind
graph: ../../graphs/cosines.yaml
runs:
  - {name: a}
metrics:
  - {name: m, topic: /cos/measured, kind: rms_eror, field: position.0, reference: /cos/reference}
plots:
  - {name: p, topic: /cos/a, kind: line, fields: [position.0]}
