# expect: unknown_keys.yaml:8:1: error: key 'metric': unknown key in an experiment file; did you mean 'metrics'?
# expect: unknown_keys.yaml:7:15: error: key 'runs.a.variant': unknown key in a run; did you mean 'variants'? valid: name, description, variants, sets, paper
# expect: 2 errors
experiment: unknown_keys
graph: ../../graphs/cosines.yaml
runs:
  - {name: a, variant: [x]}
metric: []
