#pragma once

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace servoflow::chain {

enum class JointType { kRevolute, kContinuous, kPrismatic };

// One moving joint of the chain, in chain order (base to tip), as the URDF gives it.
struct ChainJoint {
  std::string name;
  JointType type = JointType::kRevolute;
  std::string parent_link;
  std::string child_link;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the joint (= child link) frame
  bool has_position_limits = false;  // revolute and prismatic; continuous joints have none
  double lower = 0.0;                // rad or m
  double upper = 0.0;                // rad or m
  double max_velocity = 0.0;         // rad/s or m/s, URDF <limit velocity>; 0 if not given
  double max_effort = 0.0;           // N·m or N, URDF <limit effort>; 0 if not given
};

struct ChainModelImpl;  // the KDL chain; chain_model_impl.hpp, included by this family's .cpp only

// A serial chain cut out of a URDF between a base and a tip link: its moving joints (revolute,
// continuous, prismatic; fixed joints are folded into the segments), their origins, axes and
// limits, and every link's inertia, converted to Orocos KDL by the project's own loader (the
// inertial frame's origin and rotation are applied, so KDL gets each link's inertia about its
// own frame). Immutable and cheap to copy (shared); the solvers copy what they mutate.
// The factories throw std::invalid_argument with the file and the element at fault.
class ChainModel {
 public:
  // Reads the URDF file and extracts base_link → tip_link.
  static ChainModel from_urdf_file(const std::string& path, const std::string& base_link,
                                   const std::string& tip_link);
  // Same from URDF text; `source` names it in errors (a file name, or "<string>").
  static ChainModel from_urdf_string(const std::string& xml, const std::string& source,
                                     const std::string& base_link, const std::string& tip_link);

  int dof() const;
  const std::vector<ChainJoint>& joints() const;
  // Index of a moving joint of the chain by name, or -1.
  int joint_index(const std::string& name) const;
  // Every joint name in the URDF, chain or not (to tell "not in the chain" from "no such joint").
  const std::vector<std::string>& urdf_joints() const;
  const std::string& source() const;  // the URDF's file name (or the `source` given)
  const std::string& robot_name() const;
  const std::string& base_link() const;
  const std::string& tip_link() const;
  // Total mass of the links moved by the chain (everything after base_link up to tip_link), kg.
  double moving_mass() const;

  const ChainModelImpl& impl() const { return *impl_; }

 private:
  explicit ChainModel(std::shared_ptr<const ChainModelImpl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const ChainModelImpl> impl_;
};

// Joint names of a chain as "a, b, c" (for error messages).
std::string joint_list(const ChainModel& model);

}  // namespace servoflow::chain
