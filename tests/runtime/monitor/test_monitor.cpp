// The monitoring tools against a realtime graph running in another process: topics, echo, hz,
// record. These tests share the machine's clock with the graph, so ctest runs them one at a time.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "test_util.hpp"

namespace fs = std::filesystem;
using servoflow::test::Child;
using servoflow::test::read_csv;
using servoflow::test::slurp;

namespace {

const std::string kGraph = SERVOFLOW_SOURCE_DIR "/tests/runtime/graphs/monitor_1khz.yaml";

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("servoflow_mon_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The graph, running in realtime on `domain` and recording itself into dir/run.
struct RunningGraph {
  RunningGraph(const std::string& domain, const fs::path& dir, const std::string& duration = "8")
      : child({"run", kGraph, "--domain", domain, "--duration", duration, "--record", (dir / "run").string()}) {
    ready = child.wait_for("running 'monitor_1khz'");
  }
  Child child;
  bool ready = false;
};

TEST(Monitor, TopicsListsEveryTopicWithItsType) {
  fs::path d = temp_dir("topics");
  RunningGraph g("151", d, "4");
  ASSERT_TRUE(g.ready) << g.child.err();
  Child topics({"topics", "--domain", "151", "--measure", "1"}, (d / "out.txt").string());
  ASSERT_EQ(topics.wait(), 0) << topics.err();
  std::string out = slurp(d / "out.txt");
  for (int i = 0; i < 10; ++i) {
    std::string name = "/m/s" + std::to_string(i);
    std::string type = i == 4 ? "servoflow::msg::JointState" : "servoflow::msg::ActuatorCommand";
    std::istringstream lines(out);
    bool found = false;
    for (std::string line; std::getline(lines, line);)
      if (line.rfind(name + " ", 0) == 0) {
        found = true;
        EXPECT_NE(line.find(type), std::string::npos) << line;
        EXPECT_NE(line.find("servoflow/monitor_1khz"), std::string::npos) << line;
      }
    EXPECT_TRUE(found) << name << " missing in:\n" << out;
  }
  EXPECT_EQ(g.child.wait(), 0);
}

// echo prints exactly what the run recorded for the same sequence numbers.
TEST(Monitor, EchoMatchesTheRunsOwnRecording) {
  fs::path d = temp_dir("echo");
  RunningGraph g("152", d, "3");
  ASSERT_TRUE(g.ready) << g.child.err();
  Child echo({"echo", "/m/s9", "--domain", "152", "-n", "50", "--json"}, (d / "echo.txt").string());
  ASSERT_EQ(echo.wait(), 0) << echo.err();
  ASSERT_EQ(g.child.wait(), 0) << g.child.err();
  auto csv = read_csv(d / "run" / "m.s9.csv");
  std::map<long, std::string> recorded;  // seq -> value text as in the CSV
  std::ifstream in(d / "run" / "m.s9.csv");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    recorded[std::stol(line.substr(c1 + 1, c2 - c1 - 1))] = line.substr(c2 + 1);
  }
  std::ifstream e(d / "echo.txt");
  int checked = 0;
  while (std::getline(e, line)) {
    auto s = line.find("\"seq\":"), v = line.find("\"value.0\":");
    ASSERT_NE(s, std::string::npos) << line;
    ASSERT_NE(v, std::string::npos) << line;
    long seq = std::stol(line.substr(s + 6));
    std::string value = line.substr(v + 10, line.find('}', v) - v - 10);
    ASSERT_TRUE(recorded.count(seq)) << seq;
    EXPECT_EQ(value, recorded[seq]) << "seq " << seq;
    ++checked;
  }
  EXPECT_EQ(checked, 50);
}

// The configured rate within 5 % (the criterion; this is the one timing check here).
TEST(Monitor, HzReportsTheConfiguredRate) {
  fs::path d = temp_dir("hz");
  RunningGraph g("153", d, "5");
  ASSERT_TRUE(g.ready) << g.child.err();
  Child hz({"hz", "/m/s3", "--domain", "153", "--window", "3"}, (d / "hz.txt").string());
  ASSERT_EQ(hz.wait(), 0) << hz.err();
  std::string out = slurp(d / "hz.txt");
  auto p = out.find("rate ");
  ASSERT_NE(p, std::string::npos) << out;
  double rate = std::stod(out.substr(p + 5));
  EXPECT_NEAR(rate, 1000.0, 50.0) << out;
  EXPECT_NE(out.find("latency median"), std::string::npos);
  EXPECT_EQ(g.child.wait(), 0);
}

// record catches every sample of ten 1 kHz topics over 5 s: consecutive sequence numbers.
TEST(Monitor, RecordCapturesEverySampleOfTenTopics) {
  fs::path d = temp_dir("record");
  RunningGraph g("154", d, "8");
  ASSERT_TRUE(g.ready) << g.child.err();
  Child rec({"record", "--all", "--domain", "154", "--out", (d / "rec").string(), "--duration", "5"});
  ASSERT_EQ(rec.wait(), 0) << rec.err();
  EXPECT_EQ(rec.err().find("MISSED"), std::string::npos) << rec.err();
  ASSERT_EQ(g.child.wait(), 0) << g.child.err();
  int topics = 0;
  for (int i = 0; i < 10; ++i) {
    fs::path f = d / "rec" / ("m.s" + std::to_string(i) + ".csv");
    ASSERT_TRUE(fs::exists(f)) << f;
    auto csv = read_csv(f);
    ASSERT_GT(csv.rows.size(), 4000u) << f << ": 5 s at 1 kHz";
    for (std::size_t r = 1; r < csv.rows.size(); ++r) ASSERT_EQ(csv.rows[r][1], csv.rows[r - 1][1] + 1) << f << " row " << r;
    // The same samples as the run's own recording, value for value.
    auto own = read_csv(d / "run" / f.filename());
    std::size_t offset = static_cast<std::size_t>(csv.rows[0][1] - 1);
    ASSERT_LT(offset + csv.rows.size(), own.rows.size() + 1);
    EXPECT_EQ(csv.rows.back(), own.rows[offset + csv.rows.size() - 1]) << f;
    ++topics;
  }
  EXPECT_EQ(topics, 10);
  EXPECT_TRUE(fs::exists(d / "rec" / "record.yaml"));
}

TEST(Monitor, EchoOfAMissingTopicListsTheExistingOnes) {
  fs::path d = temp_dir("missing");
  RunningGraph g("155", d, "3");
  ASSERT_TRUE(g.ready) << g.child.err();
  Child echo({"echo", "/m/s99", "--domain", "155", "--discovery", "1"});
  EXPECT_EQ(echo.wait(), 1);
  EXPECT_NE(echo.err().find("no writer of /m/s99"), std::string::npos) << echo.err();
  EXPECT_NE(echo.err().find("/m/s9"), std::string::npos) << echo.err();
  EXPECT_EQ(g.child.wait(), 0);
}

}  // namespace
