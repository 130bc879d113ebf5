# Jog: an open-loop PWM duty on one board channel for a while, then 0; the encoders are recorded.
# `servoflow jog` runs this graph (its default), after checking the channel and PWM:
#   servoflow jog --variant hw --set board.device=/dev/ttyUSB0 --channel 3 --pwm 15 --for 2s
# Without a variant it is a dry run through driver.sim. Limits and the equivalent `run`:
# docs/graphs.md#jog.
graph: jog
include: [../icasbot/robot.yaml]   # for board.device / board.baud
clock: {mode: lockstep, period: 1ms, duration: 2.5s}

nodes:
  jog:
    plugin: control.constant
    params: {channels: 6, channel: 0, value: 0.1, start_time: 0.0, duration: 2.0, unit: "1"}
    outputs: {command: /jog/command}
  driver:
    plugin: driver.sim
    params: {channels: 6, min: -0.3, max: 0.3, unit: "1"}
    inputs: {command: /jog/command}
    outputs: {applied: /jog/applied}

variants:
  hw:
    description: on a 6-channel board (or servoflow board-emu --motors 6 --model drum)
    clock: {mode: realtime}
    nodes:
      driver:
        plugin: driver.serial_board
        params: {device: "${board.device}", baud: "${board.baud}", channels: 6, min: -0.3, max: 0.3,
                 watchdog_timeout: 50ms}
        guards:  # docs/safety.md: a jogged motor that does not turn stops the jog
          stall: {measured: /jog/estimate, min_command: 0.2, min_motion: 0.02, for: 0.5s}
      estimator:
        plugin: estimator.serial_board
        params: {device: "${board.device}", baud: "${board.baud}", channels: 6, counts_per_rev: 2400, velocity_filter_hz: 50,
                 feedback_rate: 200Hz}
        outputs: {sensors: /jog/sensors, estimate: /jog/estimate}
