# expect: bad_reference.yaml:7:14: error: node 'a': key 'slope': reference ${robot.slope}: 'robot' has no 'slope'; did you mean 'slopes'?
include: [../definitions.yaml]
nodes:
  a:
    plugin: test.source
    params:
      slope: ${robot.slope}
      offset: ${robot.offset}
