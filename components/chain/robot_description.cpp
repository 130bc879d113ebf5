#include "chain/robot_description.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace servoflow::chain {

namespace {

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

std::string where(const RobotDescription& robot, const JointDrive& d) {
  return (d.where.empty() ? robot.source : d.where) + ": motor for joint '" + d.joint + "'";
}

void check_values(const RobotDescription& robot, const JointDrive& d) {
  try {
    motor::ThirdOrderMotor check(d.motor);
  } catch (const std::invalid_argument& e) {
    fail(where(robot, d) + ": " + e.what());
  }
  if (d.counts_per_rev <= 0)
    fail(where(robot, d) + ": counts_per_rev must be > 0, got " + std::to_string(d.counts_per_rev));
  const JointFriction& f = d.friction;
  if (!(f.viscous >= 0.0) || !std::isfinite(f.viscous))
    fail(where(robot, d) + ": friction viscous must be finite and >= 0, got " + std::to_string(f.viscous));
  if (!(f.coulomb >= 0.0) || !std::isfinite(f.coulomb))
    fail(where(robot, d) + ": friction coulomb must be finite and >= 0, got " + std::to_string(f.coulomb));
  if (!(f.coulomb_velocity > 0.0) || !std::isfinite(f.coulomb_velocity))
    fail(where(robot, d) + ": friction coulomb_velocity must be finite and > 0, got " +
         std::to_string(f.coulomb_velocity));
}

}  // namespace

std::vector<JointDrive> match_drives(const ChainModel& model, const RobotDescription& robot) {
  if (!(robot.voltage_limit > 0.0) || !std::isfinite(robot.voltage_limit))
    fail(robot.source + ": supply voltage_limit must be finite and > 0 (V), got " + std::to_string(robot.voltage_limit));
  std::vector<const JointDrive*> by_joint(static_cast<std::size_t>(model.dof()), nullptr);
  for (const JointDrive& d : robot.drives) {
    const int index = model.joint_index(d.joint);
    if (index < 0) {
      const auto& all = model.urdf_joints();
      if (std::find(all.begin(), all.end(), d.joint) == all.end())
        fail(where(robot, d) + ": " + model.source() + " has no joint of that name (the chain's joints: " +
             joint_list(model) + ")");
      fail(where(robot, d) + ": the joint is in " + model.source() + " but not in the chain from '" +
           model.base_link() + "' to '" + model.tip_link() + "' (or it is fixed); the chain's joints: " +
           joint_list(model));
    }
    if (by_joint[static_cast<std::size_t>(index)])
      fail(where(robot, d) + ": the joint already has a motor (" +
           (by_joint[static_cast<std::size_t>(index)]->where.empty() ? robot.source
                                                                      : by_joint[static_cast<std::size_t>(index)]->where) +
           ")");
    check_values(robot, d);
    by_joint[static_cast<std::size_t>(index)] = &d;
  }
  std::vector<JointDrive> ordered;
  for (int i = 0; i < model.dof(); ++i) {
    const JointDrive* d = by_joint[static_cast<std::size_t>(i)];
    if (!d)
      fail(robot.source + ": joint '" + model.joints()[static_cast<std::size_t>(i)].name + "' of the chain from '" +
           model.base_link() + "' to '" + model.tip_link() + "' (" + model.source() + ") has no motor");
    ordered.push_back(*d);
  }
  return ordered;
}

}  // namespace servoflow::chain
