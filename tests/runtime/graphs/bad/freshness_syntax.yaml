# The freshness, on_stale and guards keys of a node: every malformed value at its own position.
# expect: freshness_syntax.yaml:16:14: error: node 'd': key 'max_age': expected a duration such as 20ms or 0.5s, or a number of the writer's periods such as '5 periods', found 'soon'
# expect: freshness_syntax.yaml:17:15: error: node 'd': key 'on_stale': expected fault or hold_safe, found 'later'
# expect: freshness_syntax.yaml:18:39: error: node 'd': key 'inputs.in.max_age': expected a duration
# expect: freshness_syntax.yaml:18:45: error: node 'd': key 'inputs.in.colour': unknown input key; valid: topic, max_age
# expect: freshness_syntax.yaml:21:27: error: node 'd': key 'guards.saturation.level': expected a number > 0, found '0'
# expect: freshness_syntax.yaml:22:14: error: node 'd': key 'guards.stall.measured': expected a JointState topic starting with '/', found ''
# expect: freshness_syntax.yaml:23:36: error: node 'd': key 'guards.following_error.reference': expected a JointState topic starting with '/', found 'x'
# expect: freshness_syntax.yaml:23:68: error: node 'd': key 'guards.following_error.for': expected a duration such as 0.5s or 200ms, found 'fast'
# expect: freshness_syntax.yaml:23:74: error: node 'd': key 'guards.following_error.extra': unknown key of this guard; valid: reference, measured, max, for
# expect: freshness_syntax.yaml:24:7: error: node 'd': key 'guards.brake': unknown guard; 
nodes:
  src: {plugin: test.source, outputs: {out: /x}}
  d:
    plugin: test.driver
    max_age: soon
    on_stale: later
    inputs: {in: {topic: /x, max_age: -3ms, colour: red}}
    outputs: {out: /y}
    guards:
      saturation: {level: 0, window: 0.5s}
      stall: {min_command: 0.2, min_motion: 0.01, for: 1s}
      following_error: {reference: x, measured: /y, max: 0.1, for: fast, extra: 1}
      brake: {}
