# expect: node 'b': key 'processes': node is in no process; with a processes map every node needs one
# expect: no_process.yaml:7:12: error: key 'processes.one': no node 'c'; did you mean 'a'?
nodes:
  a: {plugin: test.source, outputs: {out: /x}}
  b: {plugin: test.gain, inputs: {in: /x}}
processes:
  one: [a, c]
