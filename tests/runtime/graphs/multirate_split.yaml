# Writers and readers at different rates in different processes, in lockstep: every reader must
# see exactly the sample it would see in one process (tests/runtime/test_cli.cpp compares the
# recordings byte for byte). A fast feedthrough reader of a slow writer, a fast reader without
# feedthrough (latched at the start of the instant), and a slow reader of a fast writer.
graph: multirate_split
clock: {mode: lockstep, period: 1ms, duration: 0.25s}
nodes:
  slow: {plugin: test.source, rate: 100Hz, params: {slope: 1.0}, outputs: {out: /slow}}
  fast_source: {plugin: test.source, rate: 1kHz, params: {slope: 3.0, offset: 0.5}, outputs: {out: /fast_in}}
  fast: {plugin: test.gain, rate: 1kHz, params: {gain: 2.0}, inputs: {in: /slow}, outputs: {out: /fast}}
  latched: {plugin: test.delay, rate: 1kHz, params: {gain: -1.0}, inputs: {in: /slow}, outputs: {out: /latched}}
  slow_reader: {plugin: test.gain, rate: 200Hz, params: {gain: 0.5}, inputs: {in: /fast_in}, outputs: {out: /slow_out}}
processes:
  a: [slow, slow_reader]
  b: [fast_source, fast, latched]
