# The UR5e-class arm (robot.urdf, robot.yaml) tracking a joint-space cosine rise on all six
# joints, from rest against gravity, with the two-link paper's hybrid computed torque (each joint
# its own motor; τ, dτ/dt by RNE plus the joints' friction on the desired trajectory) at 1 kHz.
# Variants: the ablation, a PID per joint on the same gains. Gains, step: docs/chain.md#arm6.
#   trajectory -> dynamics (τ, dτ/dt) -> controller -> driver -> plant -> controller
graph: arm6_joint_tracking
include: [robot.yaml]
clock: {mode: lockstep, period: 1ms, duration: 3s}

nodes:
  trajectory:
    plugin: trajectory.cosine
    params: {channels: 6, amplitudes: [0.4, -0.3, 0.4, 0.5, 0.5, 0.6], duration: 1.0}
    outputs: {reference: /arm6/reference, reference_rate: /arm6/reference_rate}

  dynamics:
    plugin: dynamics.chain_inverse
    params: {robot: robot.yaml, mode: desired, friction: true}  # τ includes the joints' friction
    inputs: {reference: /arm6/reference, reference_rate: /arm6/reference_rate}
    outputs: {load_torque: /arm6/load_torque}

  controller:
    plugin: control.hybrid_chain
    params:
      robot: robot.yaml
      k: [860, 3.7, 0]   # V/rad, V/(rad/s): ωn = 150 rad/s, ζ = 1 on either drive size
      k_units: volts
      variant: hybrid
    inputs:
      reference: /arm6/reference
      reference_rate: /arm6/reference_rate
      measured: /arm6/plant_state
      load_torque: /arm6/load_torque
    outputs: {command: /arm6/command}

  driver:
    plugin: driver.sim
    params:
      channels: 6
      min: ${supply.min}
      max: ${supply.max}
      unit: V
    inputs: {command: /arm6/command}
    outputs: {applied: /arm6/voltage}

  plant:
    plugin: plant.chain
    params: {robot: robot.yaml, integration_step: 5e-4, initial: rest}  # two RK4 steps per tick
    inputs: {voltage: /arm6/voltage}
    outputs: {truth: /arm6/plant_state, sensors: /arm6/sensors, load_torque: /arm6/load_torque_truth}

variants:
  pid:
    description: a PID per joint on the arm's state, no model (ki for the gravity load)
    nodes:
      dynamics: null
      controller:
        plugin: control.pid
        params: {channels: 6, kp: 860, ki: 8600, kd: 3.7, derivative: rates, output_min: -48, output_max: 48,
                 input_unit: rad, output_unit: V}
        inputs: {reference_rate: null, load_torque: null}
  no_computed_torque:
    description: feedback + feedforward, d not cancelled
    nodes: {controller: {params: {variant: no_computed_torque}}}
  no_feedforward:
    description: feedback + cancellation of d, no (sI - A) x_d path
    nodes: {controller: {params: {variant: no_feedforward}}}
  state_feedback_only:
    description: the linear state feedback alone
    nodes: {controller: {params: {variant: state_feedback_only}}}
  no_friction_model:
    description: the hybrid law with τ from RNE alone (the joints' friction left to the feedback)
    nodes: {dynamics: {params: {friction: false}}}
  fine_step:
    description: the plant at half the RK4 step, for the step's accuracy
    nodes: {plant: {params: {integration_step: 2.5e-4}}}
