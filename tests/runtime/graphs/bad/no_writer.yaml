# expect: node 'g': key 'inputs.in': no node writes /nothing; did you mean '/nothin'?
nodes:
  a: {plugin: test.source, outputs: {out: /nothin}}
  g: {plugin: test.gain, inputs: {in: /nothing}}
