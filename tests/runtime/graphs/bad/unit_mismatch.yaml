# expect: unit_mismatch.yaml:7:18: error: node 'g': key 'inputs.in': unit mismatch on /x: 'src' writes V, this input expects A
nodes:
  src: {plugin: test.source, params: {unit: V}, outputs: {out: /x}}
  g:
    plugin: test.gain
    params: {unit: A}
    inputs: {in: /x}
