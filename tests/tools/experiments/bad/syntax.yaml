# expect: syntax.yaml:6:5: error: YAML syntax: end of map flow not found
experiment: syntax
graph: ../../graphs/cosines.yaml
runs:
  - {name: a
  - {name: b}
