# expect: unknown_port.yaml:4:44: error: node 'a': key 'outputs.outt': test.source has no output 'outt'; did you mean 'out'?
# expect: unknown_port.yaml:5:40: error: node 'g': key 'inputs.inn': test.gain has no input 'inn'
nodes:
  a: {plugin: test.source, outputs: {outt: /x}}
  g: {plugin: test.gain, inputs: {inn: /x}}
