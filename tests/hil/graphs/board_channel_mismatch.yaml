# expect: node 'estimator': configure failed: board /dev/servoflow-test-board: estimator has 2 channels but driver 'driver' has 1; they must agree
# The two blocks of one board share its connection, so they must agree on what it carries.
clock: {mode: realtime, period: 1ms, duration: 1s}
nodes:
  src: {plugin: control.constant, params: {channels: 1}, outputs: {command: /cmd}}
  driver:
    plugin: driver.serial_board
    params: {device: /dev/servoflow-test-board, channels: 1}
    inputs: {command: /cmd}
  estimator:
    plugin: estimator.serial_board
    params: {device: /dev/servoflow-test-board, channels: 2}
    outputs: {estimate: /est}
