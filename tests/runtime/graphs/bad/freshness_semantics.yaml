# Freshness bounds and guards that load but cannot work: who may hold safe, bounds below the writer's rate, guard topics.
# expect: freshness_semantics.yaml:13:15: error: node 'g': key 'on_stale': on_stale: hold_safe needs a safe state, and only drivers have one (this is a generic)
# expect: freshness_semantics.yaml:14:13: error: node 'g': key 'guards': guards watch a driver's output; this node is a generic
# expect: freshness_semantics.yaml:19:39: error: node 'd': key 'inputs.in.max_age': max_age 15 ms is less than 2 periods of its writer 'src' (10 ms): one late tick would make it stale
# expect: freshness_semantics.yaml:22:25: error: node 'd': key 'guards.stall.measured': /j is JointState[2] in V; this guard needs JointState[1], one channel per output of the driver
# expect: freshness_semantics.yaml:23:36: error: node 'd': key 'guards.following_error.reference': no node writes /nothing;
clock: {period: 1ms}
nodes:
  src: {plugin: test.source, rate: 100Hz, outputs: {out: /x}}
  j: {plugin: test.source, params: {type: joint, channels: 2}, outputs: {out: /j}}
  g:
    plugin: test.gain
    on_stale: hold_safe
    guards: {saturation: {level: 1, window: 1s}}
    inputs: {in: /x}
    outputs: {out: /g}
  d:
    plugin: test.driver
    inputs: {in: {topic: /x, max_age: 15ms}}
    outputs: {out: /y}
    guards:
      stall: {measured: /j, min_command: 0.2, min_motion: 0.01, for: 1s}
      following_error: {reference: /nothing, measured: /j, max: 0.1, for: 1s}
