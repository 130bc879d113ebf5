graph_file: graphs/two_link/hybrid.yaml
variants: []
sets: []
process: all
resolved:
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
        mode: desired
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
        motor: ${motors.joint1}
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
      description: x(0) = x_d(0) and k on u over the 1 s rise, the paper's zero-error claim (Section III; the acceleration step at T is outside the claim, and k on u barely corrects it)
      clock: {duration: 1s}
      nodes:
        controller: {params: {k_units: u}}
        plant:
          params:
            initial: state
            initial_acceleration: [4.934802200544679, 4.934802200544679]
    fast:
      description: every block at 100 kHz, one RK4 step per tick (closest to continuous control)
      clock: {period: 10us}
    hold_1khz:
      description: trajectory, dynamics, controller and driver at 1 kHz on the true state, plant at 10 kHz; isolates the cost of the zero-order hold from that of the sensor
      nodes:
        trajectory: {rate: 1kHz}
        dynamics: {rate: 1kHz}
        controller: {rate: 1kHz}
        driver: {rate: 1kHz}
        plant: {rate: 10kHz}
    sampled:
      description: controller, estimator, trajectory, dynamics and driver at 1 kHz (ZOH), encoder estimate with a filtered velocity, plant at 10 kHz with 10 us RK4 steps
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
definitions:
  arm:
    l1: 1.0
    l2: 1.0
    m1: 1.0
    m2: 1.0
    g: 9.81
    mass_model: point
    gravity: true
  motors:
    joint1: &1
      R: 0.1
      L: 0.001
      Km: 0.02
      Kb: 0.02
      Jm: 0.0001
      Bm: 0.001
      gear_ratio: 0.02
    joint2: *1
  supply:
    voltage_limit: 24.0
    min: -24.0
    max: 24.0
  encoders:
    counts_per_rev: 4096
