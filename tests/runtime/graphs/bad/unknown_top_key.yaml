# expect: unknown_top_key.yaml:4:1: error: key 'nodez': unknown top-level key; did you mean 'nodes'?
# expect: a graph needs a non-empty 'nodes' map
graph: typo
nodez:
  a: {plugin: test.source}
