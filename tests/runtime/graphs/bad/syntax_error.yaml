# expect: syntax_error.yaml:6:
# expect: YAML syntax
graph: broken
nodes:
  a: {plugin: test.source
  b: [
