# The two-link paper's hybrid computed-torque control (Fateh & Izadbakhsh, Fig. 2) and its
# ablation (Figs. 4-11): both joints track a - a cos(pi t / T), a = 0.5 rad, T = 1 s, for 2 s.
#   trajectory -> dynamics (tau, dtau/dt) -> controller -> driver -> plant -> controller
# Rates, the ablation and rate variants, and the gains: docs/graphs.md#two-link-hybrid.
graph: two_link_hybrid
include: [robot.yaml]
clock: {mode: lockstep, period: 100us, duration: 2s}

nodes:
  trajectory:
    plugin: trajectory.cosine
    params: {channels: 2, amplitude: 0.5, duration: 1.0}
    outputs: {reference: /two_link/reference, reference_rate: /two_link/reference_rate}

  dynamics:
    plugin: dynamics.two_link_inverse
    params:
      arm: ${arm}
      mode: desired          # Eq. (22): τ on the desired trajectory
    inputs: {reference: /two_link/reference, reference_rate: /two_link/reference_rate}
    outputs: {load_torque: /two_link/load_torque}

  controller:
    plugin: control.hybrid
    params:
      channels: 2
      k: [100, 16, 0]
      k_units: volts
      variant: hybrid
      voltage_limit: ${supply.voltage_limit}
      motor: ${motors.joint1}  # both joints have the Table I motor
    inputs:
      reference: /two_link/reference
      reference_rate: /two_link/reference_rate
      measured: /two_link/plant_state
      load_torque: /two_link/load_torque
    outputs: {command: /two_link/command}

  driver:
    plugin: driver.sim
    params:
      channels: 2
      min: ${supply.min}
      max: ${supply.max}
      unit: V
    inputs: {command: /two_link/command}
    outputs: {applied: /two_link/voltage}

  plant:
    plugin: plant.two_link
    params:
      arm: ${arm}
      motor1: ${motors.joint1}
      motor2: ${motors.joint2}
      integration_step: 1e-5
      initial: rest
      counts_per_rev: ${encoders.counts_per_rev}
    inputs: {voltage: /two_link/voltage}
    outputs:
      truth: /two_link/plant_state
      sensors: /two_link/sensors
      load_torque: /two_link/load_torque_truth

variants:
  urdf:
    description: the same arm from robot.urdf and robot_chain.yaml through the chain blocks
      (dynamics.chain_inverse, control.hybrid_chain, plant.chain); list it before the others
      (--variant urdf --variant no_feedforward), whose changes then apply to the chain blocks
    nodes:
      dynamics:
        plugin: dynamics.chain_inverse
        params: {robot: robot_chain.yaml, mode: desired}
      controller:
        plugin: control.hybrid_chain
        params: {robot: robot_chain.yaml, k: [100, 16, 0], k_units: volts, variant: hybrid}
      plant:
        plugin: plant.chain
        params: {robot: robot_chain.yaml, integration_step: 1e-5, initial: rest}
  no_computed_torque:
    description: feedback + feedforward, d not cancelled (the paper's Fig. 8)
    nodes: {controller: {params: {variant: no_computed_torque}}}
  no_feedforward:
    description: feedback + cancellation of d, no (sI - A) x_d path (Fig. 10)
    nodes: {controller: {params: {variant: no_feedforward}}}
  state_feedback_only:
    description: the linear state feedback alone (Fig. 11)
    nodes: {controller: {params: {variant: state_feedback_only}}}
  hybrid_measured:
    description: tau and dtau/dt from the measured q, qd, qdd (jerk from the reference)
    nodes:
      dynamics:
        params: {mode: measured}
        inputs: {measured: /two_link/plant_state}
      controller: {params: {variant: hybrid_measured}}
  consistent_start:
    description: x(0) = x_d(0) and k on u over the 1 s rise, the paper's zero-error claim
      (Section III; the acceleration step at T is outside the claim, and k on u barely corrects it)
    clock: {duration: 1s}
    nodes:
      controller: {params: {k_units: u}}
      plant:
        params:
          initial: state
          initial_acceleration: [4.934802200544679, 4.934802200544679]  # a pi^2 / T^2
  fast:
    description: every block at 100 kHz, one RK4 step per tick (closest to continuous control)
    clock: {period: 10us}
  hold_1khz:
    description: trajectory, dynamics, controller and driver at 1 kHz on the true state, plant at
      10 kHz; isolates the cost of the zero-order hold from that of the sensor
    nodes:
      trajectory: {rate: 1kHz}
      dynamics: {rate: 1kHz}
      controller: {rate: 1kHz}
      driver: {rate: 1kHz}
      plant: {rate: 10kHz}
  sampled:
    description: controller, estimator, trajectory, dynamics and driver at 1 kHz (ZOH), encoder
      estimate with a filtered velocity, plant at 10 kHz with 10 us RK4 steps
    nodes:
      trajectory: {rate: 1kHz}
      dynamics: {rate: 1kHz}
      controller:
        rate: 1kHz
        inputs: {measured: /two_link/estimate}
      driver: {rate: 1kHz}
      plant: {rate: 10kHz}
      estimator:
        plugin: estimator.encoder
        rate: 1kHz
        params:
          channels: 2
          counts_per_rev: ${encoders.counts_per_rev}
          velocity_filter_hz: 100
        inputs: {sensors: /two_link/sensors}
        outputs: {estimate: /two_link/estimate}
