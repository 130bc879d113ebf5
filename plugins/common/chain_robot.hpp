#pragma once
// The servoflow robot file of a serial chain (graphs/two_link/robot_chain.yaml,
// graphs/arm6/robot.yaml) read the same way by every chain block: kinematics.chain_fk,
// kinematics.chain_ik, dynamics.chain_inverse, plant.chain and control.hybrid_chain. The file
// names the URDF (relative to itself), the chain's base and tip links, the supply and one drive
// per URDF joint; it is read strictly (an unknown or missing key, a value of the wrong type is an
// error with file:line:col and what is valid), then the URDF is loaded and the drives matched
// against its chain (components/chain: a drive for a joint the URDF lacks or outside the chain,
// a chain joint without a drive). Not a plugin family; included as "../common/chain_robot.hpp".

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "chain/chain_model.hpp"
#include "chain/robot_description.hpp"
#include "servoflow/sdk/block.hpp"
#include "servoflow/sdk/messages.hpp"

namespace servoflow {

struct ChainRobot {
  std::string file;  // the robot file
  std::string urdf;  // the URDF it names, resolved against the robot file's folder
  chain::ChainModel model;
  std::vector<chain::JointDrive> drives;  // in chain order
  double voltage_limit = 0.0;             // supply.voltage_limit, V
};

namespace chain_robot_detail {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  std::string at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    return m.is_null() ? file_ : file_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    throw ConfigError(at(n) + ": " + what);
  }
  // Refuses keys of `map` outside `valid`.
  void only(const YAML::Node& map, const std::string& where, const std::vector<std::string>& valid) const {
    if (!map.IsMap()) fail(map, where + ": expected a map");
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string k = it->first.Scalar();
      bool ok = false;
      for (const auto& v : valid) ok = ok || v == k;
      if (!ok) {
        std::string list;
        for (const auto& v : valid) list += (list.empty() ? "" : ", ") + v;
        fail(it->first, where + ": unknown key '" + k + "'; valid: " + list);
      }
    }
  }
  YAML::Node need(const YAML::Node& map, const std::string& key, const std::string& where,
                  const std::string& what) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, where + ": missing key '" + key + "' (" + what + ")");
    return n;
  }
  std::string text(const YAML::Node& map, const std::string& key, const std::string& where,
                   const std::string& what) const {
    const YAML::Node n = need(map, key, where, what);
    if (!n.IsScalar() || n.Scalar().empty()) fail(n, where + "." + key + ": expected a name (" + what + ")");
    return n.Scalar();
  }
  double number(const YAML::Node& map, const std::string& key, const std::string& where, const std::string& what,
                const double* fallback = nullptr) const {
    const YAML::Node n = map[key];
    if (!n && fallback) return *fallback;
    need(map, key, where, what);
    try {
      if (n.IsScalar()) return n.as<double>();
    } catch (const YAML::Exception&) {
    }
    fail(n, where + "." + key + ": expected a number (" + what + "), found " +
                (n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("a list or map")));
  }

 private:
  std::string file_;
};

}  // namespace chain_robot_detail

// Reads the robot file at `path` and the URDF it names. Throws ConfigError (YAML problems, with
// file:line:col) or std::invalid_argument (URDF and drive checks of components/chain).
inline ChainRobot load_chain_robot(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw ConfigError("robot: no robot file given");
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw ConfigError(path + ": no such robot file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": not valid YAML: " + e.msg);
  }
  const chain_robot_detail::Reader r(path);
  r.only(root, "robot file", {"urdf", "base_link", "tip_link", "supply", "drives"});
  const std::string urdf_name = r.text(root, "urdf", "robot file", "the URDF, relative to this file");
  const std::string urdf = fs::path(urdf_name).is_absolute()
                               ? urdf_name
                               : (fs::path(path).parent_path() / urdf_name).lexically_normal().string();
  const std::string base = r.text(root, "base_link", "robot file", "the URDF link the chain starts from");
  const std::string tip = r.text(root, "tip_link", "robot file", "the URDF link at the tool");
  const YAML::Node supply = r.need(root, "supply", "robot file", "voltage_limit, min, max in V");
  r.only(supply, "supply", {"voltage_limit", "min", "max"});
  const YAML::Node drives = r.need(root, "drives", "robot file", "one drive per URDF joint of the chain");
  if (!drives.IsMap() || drives.size() == 0) r.fail(drives, "drives: expected a map of URDF joint name: drive");

  chain::RobotDescription d;
  d.source = path;
  d.voltage_limit = r.number(supply, "voltage_limit", "supply", "V, every motor's command is saturated at +-this");
  for (auto it = drives.begin(); it != drives.end(); ++it) {
    chain::JointDrive j;
    j.joint = it->first.Scalar();
    j.where = r.at(it->first);
    const std::string w = "drives." + j.joint;
    const YAML::Node n = it->second;
    r.only(n, w, {"motor", "counts_per_rev", "friction"});
    const YAML::Node m = r.need(n, "motor", w, "R, L, Km, Kb, Jm, Bm, gear_ratio");
    const std::string wm = w + ".motor";
    r.only(m, wm, {"R", "L", "Km", "Kb", "Jm", "Bm", "gear_ratio"});
    j.motor.R = r.number(m, "R", wm, "armature resistance, Ohm");
    j.motor.L = r.number(m, "L", wm, "armature inductance, H");
    j.motor.Km = r.number(m, "Km", wm, "torque constant, N*m/A");
    j.motor.Kb = r.number(m, "Kb", wm, "back-emf constant, V*s/rad");
    j.motor.Jm = r.number(m, "Jm", wm, "rotor inertia, kg*m^2");
    j.motor.Bm = r.number(m, "Bm", wm, "rotor viscous damping, N*m*s/rad");
    j.motor.r = r.number(m, "gear_ratio", wm, "load angle = gear_ratio x motor angle");
    const double cpr = r.number(n, "counts_per_rev", w, "load-side quadrature counts per revolution");
    if (cpr != static_cast<double>(static_cast<int>(cpr)))
      r.fail(n["counts_per_rev"], w + ".counts_per_rev: expected a whole number of counts");
    j.counts_per_rev = static_cast<int>(cpr);
    if (const YAML::Node f = n["friction"]) {
      const std::string wf = w + ".friction";
      r.only(f, wf, {"viscous", "coulomb", "coulomb_velocity"});
      const chain::JointFriction none;
      j.friction.viscous = r.number(f, "viscous", wf, "N*m*s/rad", &none.viscous);
      j.friction.coulomb = r.number(f, "coulomb", wf, "N*m", &none.coulomb);
      j.friction.coulomb_velocity = r.number(f, "coulomb_velocity", wf, "rad/s", &none.coulomb_velocity);
    }
    d.drives.push_back(j);
  }
  chain::ChainModel model = chain::ChainModel::from_urdf_file(urdf, base, tip);
  if (model.dof() > kMaxChannels)
    throw ConfigError(path + ": the chain has " + std::to_string(model.dof()) + " joints; a port carries at most " +
                      std::to_string(kMaxChannels));
  std::vector<chain::JointDrive> ordered = chain::match_drives(model, d);
  return ChainRobot{path, urdf, std::move(model), std::move(ordered), d.voltage_limit};
}

// The `robot` parameter every chain block takes: the robot file, relative to the graph (or the
// file that names it).
inline void declare_chain_robot(ParamSchema& s, std::string* path) {
  s.add("robot", path, "servoflow robot file beside the URDF (drives, supply); relative to the file naming it")
      .required()
      .unit = "file";
}

}  // namespace servoflow
