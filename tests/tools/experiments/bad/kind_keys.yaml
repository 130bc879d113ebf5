# expect: kind_keys.yaml:10:5: error: key 'metrics.e.reference': missing: kind max_abs_error compares topic with a reference topic
# expect: kind_keys.yaml:11:82: error: key 'metrics.t.threshold': not used by kind max_abs; it applies to: any_abs_at_least
# expect: kind_keys.yaml:12:5: error: key 'metrics.h.threshold': missing: any_abs_at_least needs a threshold
# expect: kind_keys.yaml:13:5: error: key 'metrics.f.fields': missing: the column(s) of the topic
# expect: kind_keys.yaml:14:121: error: key 'metrics.r.reference_fields': 1 reference fields for 2 fields; they are paired in order
experiment: kind_keys
graph: ../../graphs/cosines.yaml
runs: [{name: a}]
metrics:
  - {name: e, kind: max_abs_error, topic: /cos/measured, field: position.0}
  - {name: t, kind: max_abs, topic: /cos/measured, field: position.0, threshold: 2}
  - {name: h, kind: any_abs_at_least, topic: /cos/measured, field: position.0}
  - {name: f, kind: max, topic: /cos/measured}
  - {name: r, kind: rms_error, topic: /cos/measured, fields: [position.0, velocity.0], reference: /r, reference_fields: [position.0]}
