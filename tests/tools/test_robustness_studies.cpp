// The two robustness studies of the repository at a reduced sample count (--samples: the first
// samples of the full studies, whose results docs/results/ gives):
//   - graphs/two_link/robustness.yaml: the drawn masses and motor constants reach the plant node
//     only; the computed torque (dynamics) and the controller's motor model keep the robot file;
//     every case sees the same plants; the hybrid law tracks better than its ablations on each;
//   - graphs/icasbot/robustness.yaml: the six per-motor factors reach the plant only; Eq. (19)
//     tracks better than the traditional PID on each plant.
// No DDS (the local executor's batch workers).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "test_util.hpp"

namespace fs = std::filesystem;
using servoflow::test::Child;

namespace {

const fs::path kGraphs = fs::path(SERVOFLOW_SOURCE_DIR) / "graphs";

using Table = std::map<std::string, std::map<std::string, std::string>>;

Table read_summary(const fs::path& file) {
  Table out;
  std::ifstream in(file);
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream s(l);
    for (std::string f; std::getline(s, f, ',');) v.push_back(f);
    if (!l.empty() && l.back() == ',') v.push_back("");
    return v;
  };
  if (!std::getline(in, line)) return out;
  const auto header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) out[cells[0]][header[i]] = cells[i];
  }
  return out;
}

fs::path run_study(const fs::path& file, const std::string& name, int samples) {
  const fs::path out = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / name;
  fs::remove_all(out);
  Child c({"experiment", file.string(), "--out", out.string(), "--samples", std::to_string(samples), "--no-progress"},
          out.string() + ".stdout");
  EXPECT_EQ(c.wait(), 0) << c.err();
  return out;
}

double num(const Table& t, const std::string& run, const std::string& col) { return std::stod(t.at(run).at(col)); }

TEST(RobustnessStudies, TwoLinkPerturbsThePlantAndKeepsTheControllersModel) {
  const fs::path out = run_study(kGraphs / "two_link" / "robustness.yaml", "two_link_robustness", 3);
  const Table s = read_summary(out / "summary.csv");
  ASSERT_EQ(s.size(), 12u) << "4 cases x 3 samples";
  const char* keys[] = {"plant.arm.m1", "plant.arm.m2", "plant.motor1.Km", "plant.motor1.Kb", "plant.motor2.Km", "plant.motor2.Kb"};
  for (int i = 0; i < 3; ++i) {
    const std::string sample = "-s000" + std::to_string(i);
    for (const char* c : {"no_computed_torque", "no_feedforward", "state_feedback_only"}) {
      SCOPED_TRACE(std::string(c) + sample);
      ASSERT_EQ(s.at(c + sample).at("status"), "ok");
      for (const char* k : keys) EXPECT_EQ(s.at(c + sample).at(k), s.at("hybrid" + sample).at(k)) << "the same plant";
      // Cancelling d and feeding forward is what makes the hybrid law accurate: without either the
      // joint-1 error is larger on every perturbed plant.
      EXPECT_LT(num(s, "hybrid" + sample, "max_err_j1"), num(s, c + sample, "max_err_j1"));
    }
    EXPECT_EQ(s.at("hybrid" + sample).at("plant.motor1.Km"), s.at("hybrid" + sample).at("plant.motor1.Kb")) << "one draw for both";
    const double m1 = num(s, "hybrid" + sample, "plant.arm.m1"), km = num(s, "hybrid" + sample, "plant.motor2.Km");
    EXPECT_GE(m1, 0.8);
    EXPECT_LE(m1, 1.2);
    EXPECT_GE(km, 0.018);
    EXPECT_LE(km, 0.022);
  }

  const YAML::Node run = YAML::LoadFile((out / "runs" / "hybrid-s0001" / "run.yaml").string());
  const YAML::Node nodes = run["resolved"]["nodes"], defs = run["definitions"];
  EXPECT_EQ(nodes["plant"]["params"]["arm"]["m1"].as<std::string>(), s.at("hybrid-s0001").at("plant.arm.m1"));
  EXPECT_EQ(nodes["plant"]["params"]["motor1"]["Kb"].as<std::string>(), s.at("hybrid-s0001").at("plant.motor1.Km"));
  EXPECT_EQ(nodes["dynamics"]["params"]["arm"].as<std::string>(), "${arm}") << "the computed torque's model";
  EXPECT_EQ(nodes["controller"]["params"]["motor"].as<std::string>(), "${motors.joint1}") << "the controller's motor model";
  EXPECT_EQ(defs["arm"]["m1"].as<double>(), 1.0) << "the robot file as written";
  EXPECT_EQ(defs["motors"]["joint1"]["Km"].as<double>(), 0.02);
  EXPECT_EQ(run["study"]["values"]["plant.arm.m2"].as<std::string>(), s.at("hybrid-s0001").at("plant.arm.m2"));
}

TEST(RobustnessStudies, IcasbotMotorMismatchReachesThePlantOnly) {
  const fs::path out = run_study(kGraphs / "icasbot" / "robustness.yaml", "icasbot_robustness", 2);
  const Table s = read_summary(out / "summary.csv");
  ASSERT_EQ(s.size(), 6u) << "3 cases x 2 samples";
  for (int i = 0; i < 2; ++i) {
    const std::string sample = "-s000" + std::to_string(i);
    SCOPED_TRACE(sample);
    ASSERT_EQ(s.at("eq19" + sample).at("status"), "ok");
    ASSERT_EQ(s.at("traditional" + sample).at("status"), "ok");
    EXPECT_LT(num(s, "eq19" + sample, "max_err"), num(s, "traditional" + sample, "max_err"));
    for (int m = 0; m < 6; ++m) {
      const double f = num(s, "eq19" + sample, "plant.motor_mismatch." + std::to_string(m));
      EXPECT_GE(f, 0.9);
      EXPECT_LE(f, 1.1);
    }
  }
  const YAML::Node run = YAML::LoadFile((out / "runs" / "eq19-s0001" / "run.yaml").string());
  const YAML::Node nodes = run["resolved"]["nodes"];
  for (int m = 0; m < 6; ++m)
    EXPECT_EQ(nodes["plant"]["params"]["motor_mismatch"][m].as<std::string>(),
              s.at("eq19-s0001").at("plant.motor_mismatch." + std::to_string(m)));
  EXPECT_EQ(nodes["pwm_map"]["params"]["tables"].as<std::string>(), "${pwm_tables}") << "the feedforward's calibrated tables";
  EXPECT_EQ(nodes["plant"]["params"]["plant_mismatch"].as<double>(), 1.0);
}

}  // namespace
