# expect: names.yaml:7:8: error: key 'graph': cannot open 'no_such_graph.yaml' (looked for 
# expect: names.yaml:10:12: error: key 'runs[1].name': 'a' is used twice in runs
# expect: names.yaml:11:12: error: key 'runs[2].name': 'b/c': use letters, digits, '_', '-' and '.' (it names a file)
# expect: names.yaml:12:23: error: key 'runs.d.paper.max_er': no metric 'max_er'; did you mean 'max_err'? valid: max_err
# expect: names.yaml:16:54: error: key 'plots.p.runs': no run 'dd'; did you mean 'd'? valid: a, b/c, d (or all)
experiment: names
graph: no_such_graph.yaml
runs:
  - {name: a}
  - {name: a}
  - {name: b/c}
  - {name: d, paper: {max_er: 1}}
metrics:
  - {name: max_err, kind: max_abs_error, topic: /m, field: position.0, reference: /r}
plots:
  - {name: p, topic: /m, fields: [position.0], runs: [d, dd]}
