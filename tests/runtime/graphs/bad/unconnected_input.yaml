# expect: node 'g': key 'inputs.in': required input is not connected (ActuatorCommand[1] in V: input)
nodes:
  g:
    plugin: test.gain
    outputs: {out: /y}
