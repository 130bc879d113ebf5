# expect: unknown_plugin.yaml:5:13: error: node 'a': key 'plugin': unknown block 'test.sorce'
# expect: did you mean 'test.source'?
nodes:
  a:
    plugin: test.sorce
