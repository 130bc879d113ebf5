# expect: types.yaml:9:25: error: key 'runs.a.variants': expected a list of strings, found a map
# expect: types.yaml:11:12: error: key 'runs.b.sets': 'pid.kp': expected node.param=value (or clock.key=value), as for servoflow run --set
# expect: types.yaml:13:93: error: key 'metrics.m.window.from': expected a number, found 'soon'
# expect: types.yaml:14:86: error: key 'metrics.w.window': from (2 s) is after to (1 s)
# expect: types.yaml:15:22: error: key 'metrics.x.topic': a topic name starts with '/', found 'cos/measured'
experiment: types
graph: ../../graphs/cosines.yaml
runs:
  - {name: a, variants: {x: 1}}
  - name: b
    sets: [pid.kp]
metrics:
  - {name: m, kind: max, topic: /cos/measured, field: position.0, unit: rad, window: {from: soon}}
  - {name: w, kind: max, topic: /cos/measured, field: position.0, unit: rad, window: {from: 2, to: 1}}
  - {name: x, topic: cos/measured, kind: max, field: position.0}
