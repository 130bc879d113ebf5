#pragma once
// The parameters of the simulated ICaSbot (plant.cable_robot's `params:`): the robot file's
// geometry, platform and motor tables plus the simulation settings, declared under the plant's keys
// and turned into a plants::CableRobotPlantParams. Shared by the plant.cable_robot block and
// `servoflow board-emu --model icasbot` (tools/servoflow/board_emu.cpp), so the emulated rig reads
// the robot file exactly as the simulated one does. Header-only; build() throws ConfigError or
// std::invalid_argument.

#include <string>
#include <utility>
#include <vector>

#include "cable_robot_params.hpp"
#include "drum_motor_params.hpp"
#include "plants/cable_robot_plant.hpp"

namespace servoflow {

struct CableRobotPlantParamsBinding {
  CableRobotParams robot;
  CablePlatformParamsBinding platform;
  DrumMotorTablesBinding motors;
  double substep = 2.0e-4;
  int counts_per_rev = 2400;
  double noise_std = 0.0;
  int seed = 1;
  std::vector<double> initial_pose;

  void declare(ParamSchema& s) {
    robot.declare(s);
    platform.declare(s);
    motors.declare(s);
    s.add("substep", &substep, "largest integration step inside a tick", "s").positive().finite();
    s.add("counts_per_rev", &counts_per_rev, "drum encoder counts per revolution (600 lines x 4)").positive();
    s.add("load_cell_noise_std", &noise_std, "std of the Gaussian load-cell noise", "N").non_negative().finite();
    s.add("seed", &seed, "seed of the load-cell noise (std::mt19937_64)");
    s.add("initial_pose", &initial_pose, "pose at t = 0, at rest; empty = geometry.reference_pose", "m, rad")
        .size(6)
        .finite()
        .or_empty();
  }

  plants::CableRobotPlantParams build() const {
    plants::CableRobotPlantParams p;
    p.geometry = robot.geometry();
    if (p.geometry.cable_count() != 6)
      throw ConfigError("geometry: the cable robot plant models exactly 6 cables, got " +
                        std::to_string(p.geometry.cable_count()));
    p.reference_pose = robot.reference();
    p.platform = platform.build(robot.axis());
    const auto drums = motors.build(6, motor::DrumMotorParams{}.max_substep);
    for (std::size_t i = 0; i < 6; ++i) p.motors[i] = drums[i];
    p.motor_model = motors.model;
    if (p.motor_model == motor::DrumMotorModel::physical) {
      const auto physical = motors.build_physical(6, motor::PhysicalDrumMotorParams{}.max_substep);
      for (std::size_t i = 0; i < 6; ++i) p.physical_motors[i] = physical[i];
    }
    p.substep = substep;
    p.encoder_counts_per_rev = counts_per_rev;
    p.load_cell_noise_std = noise_std;
    p.seed = static_cast<std::uint64_t>(seed);
    return p;
  }

  // initial_pose, or the reference pose when it is empty.
  kinematics::Vector6d initial(const plants::CableRobotPlantParams& p) const {
    if (initial_pose.empty()) return p.reference_pose;
    return kinematics::pose_from_list(initial_pose, "initial_pose");
  }

};

// plant.cable_robot's parameters as the ICaSbot graphs take them from the robot file
// (graphs/icasbot/parabola.yaml's plant node, minus its simulation settings): key -> YAML value,
// for bind_params_from_yaml with the robot file as definitions. `servoflow board-emu --model
// icasbot` reads the rig with it; tests/plugins checks it against the graph's plant node.
inline std::vector<std::pair<std::string, std::string>> robot_file_plant_params() {
  return {{"geometry", "${geometry}"},
          {"platform", "${platform}"},
          {"motors", "${motors}"},
          {"drum_motors_physical", "${drum_motors_physical}"},
          {"counts_per_rev", "${encoders.counts_per_rev}"},
          {"load_cell_noise_std", "${load_cells.noise_std}"},
          {"seed", "${load_cells.seed}"}};
}

}  // namespace servoflow
