# Only a recording shows that a field is misspelt: the metric is reported at its key.
experiment: misspelt
graph: ../graphs/cosines.yaml
runs:
  - {name: base}
metrics:
  - {name: max_err, kind: max_abs_error, topic: /cos/measured, field: positon.0, reference: /cos/reference}
  - {name: gone, kind: max_abs, topic: /cos/nothing, field: position.0}
