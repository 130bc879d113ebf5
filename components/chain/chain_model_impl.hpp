#pragma once
// Internal to the chain family: included by its .cpp files only, never by a public header, so
// that users of the family see Eigen and std types and nothing of KDL.

#include <chain/chain_model.hpp>

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include <string>
#include <vector>

namespace servoflow::chain {

struct ChainModelImpl {
  // KDL's Joint caches its last pose in mutable members, so a KDL::Chain must not be shared
  // between solvers that may run on different threads: every solver copies this one.
  KDL::Chain chain;
  std::vector<ChainJoint> joints;
  std::vector<std::string> urdf_joints;
  std::string source;
  std::string robot_name;
  std::string base_link;
  std::string tip_link;
  double moving_mass = 0.0;
};

inline void to_kdl(const Eigen::Ref<const Eigen::VectorXd>& v, KDL::JntArray& out) { out.data = v; }

}  // namespace servoflow::chain
