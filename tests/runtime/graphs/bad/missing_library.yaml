# expect: node 'a': key 'plugin': no plugin library provides 'nosuch.block': libservoflow_nosuch.so is not in
# expect: SERVOFLOW_PLUGIN_PATH
nodes:
  a: {plugin: nosuch.block}
