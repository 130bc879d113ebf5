# expect: unknown_param.yaml:7:14: error: node 'a': key 'slop': unknown parameter for test.source; did you mean 'slope'?
# expect: valid: channels, unit, type, slope, offset
# expect-not: has no output
nodes:
  a:
    plugin: test.source
    params: {slop: 2.0}
    outputs: {out: /x}
