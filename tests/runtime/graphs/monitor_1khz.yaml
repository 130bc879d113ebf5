# Ten 1 kHz topics in realtime, for the monitoring tools' tests (servoflow topics/echo/hz/record).
graph: monitor_1khz
clock: {mode: realtime, period: 1ms, duration: 8s}
nodes:
  s0: {plugin: test.source, params: {slope: 1.0}, outputs: {out: /m/s0}}
  s1: {plugin: test.source, params: {slope: 2.0}, outputs: {out: /m/s1}}
  s2: {plugin: test.source, params: {slope: 3.0}, outputs: {out: /m/s2}}
  s3: {plugin: test.source, params: {slope: 4.0}, outputs: {out: /m/s3}}
  s4: {plugin: test.source, params: {slope: 5.0, type: joint, unit: rad}, outputs: {out: /m/s4}}
  s5: {plugin: test.source, params: {slope: 6.0}, outputs: {out: /m/s5}}
  s6: {plugin: test.source, params: {slope: 7.0}, outputs: {out: /m/s6}}
  s7: {plugin: test.source, params: {slope: 8.0}, outputs: {out: /m/s7}}
  s8: {plugin: test.source, params: {slope: 9.0}, outputs: {out: /m/s8}}
  g9: {plugin: test.gain, params: {gain: -1.0}, inputs: {in: /m/s0}, outputs: {out: /m/s9}}
