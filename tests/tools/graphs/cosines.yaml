# A tiny graph with closed-form metrics for the experiment runner's tests: three cosine rises
# θ = a − a·cos(π t/T) (T = 1 s, held after T), no plant, 1.5 s in 1 ms ticks.
#   /cos/reference  a = 0.5, 1 kHz
#   /cos/measured   a = 0.4, 1 kHz        -> e = 0.1 (1 − cos π t), max 0.2 once held
#   /cos/slow       a = 0.4, 200 Hz       -> joined to the 1 kHz reference by "latest sample at
#                                            or before", a zero-order hold of the 200 Hz samples
graph: cosines
clock: {mode: lockstep, period: 1ms, duration: 1.5s}
nodes:
  reference:
    plugin: trajectory.cosine
    params: {amplitude: 0.5, duration: 1.0}
    outputs: {reference: /cos/reference, reference_rate: /cos/reference_rate}
  measured:
    plugin: trajectory.cosine
    params: {amplitude: 0.4, duration: 1.0}
    outputs: {reference: /cos/measured, reference_rate: /cos/measured_rate}
  slow:
    plugin: trajectory.cosine
    rate: 200Hz
    params: {amplitude: 0.4, duration: 1.0}
    outputs: {reference: /cos/slow, reference_rate: /cos/slow_rate}
