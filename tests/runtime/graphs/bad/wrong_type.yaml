# expect: wrong_type.yaml:9:14: error: node 'a': key 'slope': expected number, found 'fast'
# expect: wrong_type.yaml:10:17: error: node 'a': key 'channels': expected integer, found a list
# expect: wrong_type.yaml:11:13: error: node 'a': key 'type': 'vector' is not allowed; valid: command, joint
# expect: 3 errors
nodes:
  a:
    plugin: test.source
    params:
      slope: fast
      channels: [1, 2]
      type: vector
