#pragma once
// One run of a graph of graphs/examples/ in-process (servoflow/runner.hpp), recorded into a fresh
// folder under the test output directory, for the graph tests to read back.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "servoflow/runner.hpp"

namespace servoflow::test {

inline std::filesystem::path run_example(const std::string& graph, const std::string& out, int domain,
                                         const std::vector<std::string>& topics, const std::vector<std::string>& sets = {}) {
  const std::filesystem::path dir = std::filesystem::path(SERVOFLOW_TEST_OUTPUT_DIR) / out;
  std::filesystem::remove_all(dir);
  RunOptions o;
  o.graph_file = SERVOFLOW_SOURCE_DIR "/graphs/examples/" + graph + ".yaml";
  o.domain = domain;
  o.progress = false;
  o.record_dir = dir.string();
  o.record_topics = topics;
  o.sets = sets;
  const RunReport report = run_graph(o);
  EXPECT_EQ(report.exit_code, kExitOk) << report.message;
  return dir;
}

}  // namespace servoflow::test
