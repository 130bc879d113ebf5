// The "file" unit of a string parameter (servoflow/sdk/params.hpp), which the chain blocks'
// `robot` uses: a relative path is relative to the file that gave the value, so
// `robot: robot_chain.yaml` in a graph means the file beside the graph wherever the run starts.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "servoflow/runner.hpp"
#include "servoflow/sdk/params.hpp"

namespace {

namespace fs = std::filesystem;

TEST(FileParameter, AFileParameterIsRelativeToTheFileThatGivesIt) {
  const fs::path dir = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "file_param";
  fs::create_directories(dir / "robots");
  std::ofstream(dir / "defs.yaml") << "robot_file: robots/arm.yaml\n";
  std::string bound;
  servoflow::ParamSchema schema;
  schema.add("robot", &bound, "a robot file").unit = "file";
  servoflow::bind_params_from_yaml(schema, "robot: ${robot_file}\n", (dir / "defs.yaml").string(), "<test>");
  EXPECT_EQ(bound, (dir / "robots/arm.yaml").lexically_normal().string());
  // Absolute paths stay; a value that comes from no file (here the snippet itself) stays relative.
  servoflow::bind_params_from_yaml(schema, "{robot: /abs/arm.yaml}", (dir / "defs.yaml").string(), "<test>");
  EXPECT_EQ(bound, "/abs/arm.yaml");
  servoflow::bind_params_from_yaml(schema, "{robot: arm.yaml}", (dir / "defs.yaml").string(), "<test>");
  EXPECT_EQ(bound, "arm.yaml");
  // Without the unit a string is only a string.
  std::string plain;
  servoflow::ParamSchema other;
  other.add("robot", &plain, "a name");
  servoflow::bind_params_from_yaml(other, "robot: ${robot_file}\n", (dir / "defs.yaml").string(), "<test>");
  EXPECT_EQ(plain, "robots/arm.yaml");
}

}  // namespace
