# expect: node 'g': key 'inputs.in': size mismatch on /x: 'src' writes ActuatorCommand[2] in V, this input takes ActuatorCommand[1] in V
nodes:
  src: {plugin: test.source, params: {channels: 2}, outputs: {out: /x}}
  g: {plugin: test.gain, inputs: {in: /x}}
