#pragma once
// Test-side reader of a servoflow robot file for the chain (graphs/*/robot*.yaml): the drives
// into chain::RobotDescription, so the tests check the committed files against the URDFs. The
// product's reader belongs to the plugin; this one exists to keep the files honest.
#include <chain/chain_model.hpp>
#include <chain/robot_description.hpp>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

namespace servoflow_test {

struct RobotFile {
  servoflow::chain::RobotDescription description;
  std::string urdf;  // absolute path
  std::string base_link;
  std::string tip_link;
};

inline RobotFile read_robot_file(const std::string& path) {
  const YAML::Node root = YAML::LoadFile(path);
  RobotFile f;
  f.description.source = path;
  f.urdf = (std::filesystem::path(path).parent_path() / root["urdf"].as<std::string>()).string();
  f.base_link = root["base_link"].as<std::string>();
  f.tip_link = root["tip_link"].as<std::string>();
  f.description.voltage_limit = root["supply"]["voltage_limit"].as<double>();
  for (const auto& item : root["drives"]) {
    servoflow::chain::JointDrive d;
    d.joint = item.first.as<std::string>();
    const YAML::Node& n = item.second;
    d.where = path + ":" + std::to_string(item.first.Mark().line + 1) + ":" + std::to_string(item.first.Mark().column + 1);
    const YAML::Node& m = n["motor"];
    d.motor.R = m["R"].as<double>();
    d.motor.L = m["L"].as<double>();
    d.motor.Km = m["Km"].as<double>();
    d.motor.Kb = m["Kb"].as<double>();
    d.motor.Jm = m["Jm"].as<double>();
    d.motor.Bm = m["Bm"].as<double>();
    d.motor.r = m["gear_ratio"].as<double>();
    d.counts_per_rev = n["counts_per_rev"].as<int>();
    d.friction.viscous = n["friction"]["viscous"].as<double>();
    d.friction.coulomb = n["friction"]["coulomb"].as<double>();
    d.friction.coulomb_velocity = n["friction"]["coulomb_velocity"].as<double>();
    f.description.drives.push_back(d);
  }
  return f;
}

inline servoflow::chain::ChainModel load_chain(const RobotFile& f) {
  return servoflow::chain::ChainModel::from_urdf_file(f.urdf, f.base_link, f.tip_link);
}

}  // namespace servoflow_test
