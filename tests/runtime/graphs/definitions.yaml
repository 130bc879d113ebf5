# Definitions included by the test graphs.
robot:
  slopes: [1.0, 2.0]
  offset: 0.25
  gain: 3.0
