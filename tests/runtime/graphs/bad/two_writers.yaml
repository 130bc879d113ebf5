# expect: two_writers.yaml:4:43: error: node 'b': key 'outputs.out': topic /x already has a writer (node 'a'); a topic has exactly one writer
nodes:
  a: {plugin: test.source, outputs: {out: /x}}
  b: {plugin: test.source, outputs: {out: /x}}
