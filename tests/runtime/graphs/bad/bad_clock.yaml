# expect: bad_clock.yaml:5:15: error: key 'clock.mode': expected lockstep or realtime, found 'fast'
# expect: bad_clock.yaml:5:29: error: key 'clock.period': expected a duration such as 1ms, 0.2s or 10 (seconds), found 'soon'
# expect: bad_clock.yaml:5:35: error: key 'clock.durration': unknown key; did you mean 'duration'?
# expect: bad_clock.yaml:7:54: error: node 'a': key 'rate': expected a rate such as 1kHz, 100Hz or 1000, found 'quick'
clock: {mode: fast, period: soon, durration: 1s}
nodes:
  a: {plugin: test.source, outputs: {out: /x}, rate: quick}
