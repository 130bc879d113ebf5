# expect: missing_include.yaml:3:11: error: cannot open
# expect: nope.yaml': no such file
include: [nope.yaml]
nodes:
  a: {plugin: test.source}
