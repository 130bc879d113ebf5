// The ICaSbot's robot file read two ways: by graphs/icasbot/parabola.yaml's plant node (the
// simulation) and by `servoflow board-emu --model icasbot` (the emulated rig, through
// robot_file_plant_params and bind_params_from_yaml). Both must bind every plant parameter to the
// same value, or the hardware-in-the-loop comparison would compare two different robots.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "../../plugins/common/cable_robot_plant_params.hpp"
#include "servoflow/runner.hpp"

namespace {

const std::string kSource = SERVOFLOW_SOURCE_DIR;

std::string plant_yaml() {
  std::string yaml;
  for (const auto& [k, v] : servoflow::robot_file_plant_params()) yaml += k + ": " + v + "\n";
  return yaml;
}

TEST(RobotFile, TheEmulatedRigBindsTheRobotFileLikeTheGraphsPlant) {
  servoflow::GraphOptions g;
  g.graph_file = kSource + "/graphs/icasbot/parabola.yaml";
  const auto nodes = servoflow::graph_parameters(g);
  const servoflow::NodeParameters* plant = nullptr;
  for (const auto& n : nodes)
    if (n.name == "plant") plant = &n;
  ASSERT_NE(plant, nullptr);
  EXPECT_EQ(plant->plugin, "plant.cable_robot");
  EXPECT_EQ(plant->role, "plant");

  servoflow::CableRobotPlantParamsBinding rig;
  servoflow::ParamSchema schema;
  rig.declare(schema);
  servoflow::bind_params_from_yaml(schema, plant_yaml(), kSource + "/graphs/icasbot/robot.yaml", "test");
  servoflow::ParamSchema bound;
  rig.declare(bound);  // re-declared: each entry's text is now the bound value
  int compared = 0;
  for (const auto& e : bound.entries()) {
    if (e.key == "substep") continue;  // a simulation setting (the emulator's --substep), not the robot's
    if (e.key == "motor_mismatch") {    // a study's per-motor spread: listed in the graph for --set, all 1
      EXPECT_EQ(e.default_text, "[]") << "the rig: 1 for every motor";
      EXPECT_EQ(*plant->find(e.key), "[1, 1, 1, 1, 1, 1]");
      continue;
    }
    const std::string* sim = plant->find(e.key);
    ASSERT_NE(sim, nullptr) << e.key;
    EXPECT_EQ(e.default_text, *sim) << e.key;
    ++compared;
  }
  EXPECT_GE(compared, 15);
  // The references really resolved (these differ from the binding's defaults).
  EXPECT_DOUBLE_EQ(rig.noise_std, 0.02);
  EXPECT_EQ(rig.seed, 7);
  // And the result is a valid plant: the home pose with every cable taut.
  const servoflow::plants::CableRobotPlantParams p = rig.build();
  servoflow::plants::CableRobotPlant model(p);
  model.reset(rig.initial(p));
  EXPECT_FALSE(model.state().slack);
  EXPECT_NEAR(model.state().tension.sum(), 6 * 1.962, 0.05);  // robot.yaml: ~1.96 N per cable at home
}

TEST(RobotFile, ABadRobotFileIsReportedAtItsLineWithTheValidKeys) {
  std::ifstream in(kSource + "/graphs/icasbot/robot.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string from = "  drum_radius: 0.015";
  const auto at = s.find(from);
  ASSERT_NE(at, std::string::npos);
  s.replace(at, from.size(), "  drum_radis: 0.015");
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += s[i] == '\n';
  const std::string file = testing::TempDir() + "servoflow_bad_robot.yaml";
  std::ofstream(file) << s;
  servoflow::CableRobotPlantParamsBinding rig;
  servoflow::ParamSchema schema;
  rig.declare(schema);
  try {
    servoflow::bind_params_from_yaml(schema, plant_yaml(), file, "board-emu --model icasbot");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file + ":" + std::to_string(line) + ":3: error:"), std::string::npos) << m;
    EXPECT_NE(m.find("key 'geometry.drum_radis': unknown parameter"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'geometry.drum_radius'?"), std::string::npos) << m;
  }
  std::remove(file.c_str());
}

}  // namespace
