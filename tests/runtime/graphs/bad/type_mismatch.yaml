# expect: type_mismatch.yaml:8:18: error: node 'g': key 'inputs.in': type mismatch on /x: 'src' writes JointState, this input takes ActuatorCommand
nodes:
  src:
    plugin: test.source
    params: {type: joint}
    outputs: {out: /x}
  g:
    inputs: {in: /x}
    plugin: test.gain
