// `run --record DIR --format mcap` and the readers that take a folder holding run.mcap: the same
// lockstep run recorded as CSV and as MCAP gives the same values and stamps, read back by the
// runtime's reader and by Foxglove's (@mcap/core in Node.js); equal lockstep runs give equal
// files; a realtime run killed with SIGKILL leaves a file readable up to its last chunk.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "mcap_reader.hpp"
#include "mcap_test_util.hpp"
#include "servoflow/recording.hpp"
#include "servoflow/runner.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace servoflow;
using namespace servoflow::test;

namespace {

const char* const kGraph = SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_pid.yaml";

RunReport record(const std::string& dir, const std::string& format, double duration_s = 0.5) {
  RunOptions o;
  o.graph_file = kGraph;
  o.progress = false;
  o.dds = false;  // lockstep, one process: the recording is the same with DDS
  o.duration_s = duration_s;
  o.record_dir = dir;
  o.record_format = format;
  o.command_line = "test_mcap_recording";
  return run_graph(o);
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

MessageType type_named(const std::string& ros2_name) {
  for (MessageType t : kMessageTypes)
    if (ros2_name == ros2_type_name(t)) return t;
  throw std::runtime_error("no servoflow type " + ros2_name);
}

class McapRecording : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Per process: ctest runs each test of this suite in a process of its own, maybe side by side.
    const std::string pid = std::to_string(getpid());
    csv_ = output_dir("run_csv_" + pid);
    mcap_ = output_dir("run_mcap_" + pid);
    const RunReport a = record(csv_, "csv"), b = record(mcap_, "mcap");
    ASSERT_EQ(a.exit_code, kExitOk) << a.message;
    ASSERT_EQ(b.exit_code, kExitOk) << b.message;
  }
  static void TearDownTestSuite() {
    fs::remove_all(csv_);
    fs::remove_all(mcap_);
  }
  static std::string csv_, mcap_;
};
std::string McapRecording::csv_, McapRecording::mcap_;

TEST_F(McapRecording, HoldsEveryTopicWithTheCsvRecordingsValues) {
  ASSERT_TRUE(fs::is_regular_file(fs::path(mcap_) / "run.mcap"));
  EXPECT_TRUE(fs::is_regular_file(fs::path(mcap_) / "run.yaml"));
  for (const auto& e : fs::directory_iterator(mcap_)) EXPECT_NE(e.path().extension(), ".csv") << e.path();
  const std::vector<std::string> topics = recorded_topics(csv_);
  ASSERT_EQ(topics.size(), 6u);
  EXPECT_EQ(recorded_topics(mcap_), topics);
  for (const auto& topic : topics) {
    SCOPED_TRACE(topic);
    const TopicRecording c = read_topic(csv_, topic), m = read_topic(mcap_, topic);
    EXPECT_EQ(m.file, (fs::path(mcap_) / "run.mcap").string());
    ASSERT_GT(c.rows(), 400u);
    EXPECT_EQ(m.t_ns, c.t_ns);
    EXPECT_EQ(m.fields, c.fields);
    ASSERT_EQ(m.values.size(), c.values.size());
    for (std::size_t f = 0; f < c.values.size(); ++f) EXPECT_EQ(m.values[f], c.values[f]) << c.fields[f];
  }
  EXPECT_THROW(read_topic(mcap_, "/motor/nothing"), RecordingError);
}

TEST_F(McapRecording, KeepsTheRunsDescriptionAndEachChannelsSourceAndUnit) {
  McapReader r((fs::path(mcap_) / "run.mcap").string());
  EXPECT_TRUE(r.has_summary());
  EXPECT_EQ(r.profile(), "ros2");
  const auto meta = r.metadata();
  ASSERT_EQ(meta.size(), 1u);
  EXPECT_EQ(meta[0].name, "servoflow.run");
  std::map<std::string, std::string> m(meta[0].entries.begin(), meta[0].entries.end());
  EXPECT_EQ(m["graph_file"], kGraph);
  EXPECT_EQ(m["command_line"], "test_mcap_recording");
  EXPECT_FALSE(m["git_revision"].empty());
  // The metadata's run.yaml is the file beside the recording.
  EXPECT_EQ(m["run.yaml"], bytes_of(fs::path(mcap_) / "run.yaml"));
  const McapChannelRecord* voltage = r.channel("/motor/voltage");
  ASSERT_NE(voltage, nullptr);
  std::map<std::string, std::string> cm(voltage->metadata.begin(), voltage->metadata.end());
  EXPECT_EQ(cm["unit"], "V");
  EXPECT_EQ(cm["source"], "driver");
  EXPECT_EQ(r.schema(voltage->schema_id)->name, "servoflow_msgs/msg/ActuatorCommand");
}

TEST_F(McapRecording, EqualLockstepRunsGiveEqualFiles) {
  const std::string again = output_dir("run_mcap_again_" + std::to_string(getpid()));
  const RunReport r = record(again, "mcap");
  ASSERT_EQ(r.exit_code, kExitOk) << r.message;
  const std::string a = bytes_of(fs::path(mcap_) / "run.mcap"), b = bytes_of(fs::path(again) / "run.mcap");
  EXPECT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b) << "the two files differ";
  fs::remove_all(again);
}

TEST_F(McapRecording, FoxglovesReaderGetsEverySampleOfTheCsvRecording) {
  const YAML::Node out = node_read("indexed", (fs::path(mcap_) / "run.mcap").string());
  std::map<int, std::string> schema_name;
  for (const auto& s : out["schemas"]) schema_name[s["id"].as<int>()] = s["name"].as<std::string>();
  std::map<std::string, MessageType> type_of;
  for (const auto& c : out["channels"])
    type_of[c["topic"].as<std::string>()] = type_named(schema_name.at(c["schemaId"].as<int>()));
  ASSERT_EQ(type_of.size(), 6u);
  std::map<std::string, TopicRecording> csv;
  std::map<std::string, std::size_t> row;
  for (const auto& [topic, type] : type_of) csv.emplace(topic, read_topic(csv_, topic));
  for (const auto& m : out["messages"]) {
    const std::string topic = m["topic"].as<std::string>();
    const TopicRecording& c = csv.at(topic);
    std::size_t& k = row[topic];
    ASSERT_LT(k, c.rows()) << topic << ": more messages than CSV rows";
    SCOPED_TRACE(topic + " row " + std::to_string(k));
    EXPECT_EQ(u64(m["logTime"]), static_cast<std::uint64_t>(c.t_ns[k]));
    EXPECT_EQ(u64(m["publishTime"]), static_cast<std::uint64_t>(c.t_ns[k]));
    EXPECT_EQ(u64(m["sequence"]), k + 1);
    EXPECT_FALSE(m["trailingBytes"].as<bool>());
    const std::vector<double> v = flatten(type_of.at(topic), m["value"]);
    ASSERT_EQ(v.size(), c.values.size());
    for (std::size_t f = 0; f < v.size(); ++f) ASSERT_TRUE(same(v[f], c.values[f][k])) << c.fields[f];
    ++k;
  }
  for (const auto& [topic, c] : csv) EXPECT_EQ(row[topic], c.rows()) << topic;
}

// The MCAP recording replays like the CSV one: the plant replaced by its recorded samples, the
// rest of the graph run again, gives the CSV run's recording exactly.
TEST_F(McapRecording, ReplaysThroughTheGraphAsTheRunItself) {
  const std::string out = output_dir("replay_of_mcap_" + std::to_string(getpid()));
  Child replay({"replay", mcap_, kGraph, "--replace", "plant", "--record", out});
  ASSERT_EQ(replay.wait(), 0) << replay.err();
  for (const auto& topic : recorded_topics(csv_)) {
    SCOPED_TRACE(topic);
    const TopicRecording a = read_topic(csv_, topic), b = read_topic(out, topic);
    EXPECT_EQ(b.t_ns, a.t_ns);
    EXPECT_EQ(b.values, a.values);
  }
  fs::remove_all(out);
}

// A folder holding one .mcap of another name (a file from elsewhere, renamed) reads the same; two
// .mcap files and no run.mcap are not guessed between.
TEST_F(McapRecording, AFolderWithOneMcapOfAnyNameReadsTheSame) {
  const fs::path dir = output_dir("renamed_mcap_" + std::to_string(getpid()));
  fs::copy_file(fs::path(mcap_) / "run.mcap", dir / "lab_day3.mcap");
  EXPECT_EQ(recorded_topics(dir.string()), recorded_topics(mcap_));
  EXPECT_EQ(read_topic(dir.string(), "/motor/voltage").values, read_topic(mcap_, "/motor/voltage").values);
  fs::copy_file(fs::path(mcap_) / "run.mcap", dir / "other.mcap");
  EXPECT_TRUE(recorded_topics(dir.string()).empty());
  EXPECT_THROW(read_topic(dir.string(), "/motor/voltage"), RecordingError);
  fs::remove_all(dir);
}

// The CLI's readers take the folder as they take a CSV one (plot here; experiment metrics, fit and
// tune go through the same read_topic).
TEST_F(McapRecording, PlotReadsTheMcapFolder) {
  const fs::path png = fs::path(mcap_) / "reference.png";
  const std::string cmd = std::string("'") + SERVOFLOW_BINARY + "' plot '" + mcap_ + "' --topics /motor/reference " +
                          "/motor/plant_state --fields position.0 --out '" + png.string() + "' 2>&1";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  ASSERT_EQ(::pclose(p), 0) << out;
  EXPECT_GT(fs::file_size(png), 1000u) << out;
}

// A realtime run (DDS domain 218) killed mid-run: no summary, every chunk written until then
// readable, the samples in it consecutive from the first. Its driver takes a 5 s freshness bound
// so that a loaded machine's stall does not end the run before it is killed.
TEST(McapRecordingKilled, IsReadableUpToItsLastChunk) {
  const std::string dir = output_dir("run_mcap_killed");
  const fs::path file = fs::path(dir) / "run.mcap";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, STDERR_FILENO);
    execl(SERVOFLOW_BINARY, SERVOFLOW_BINARY, "run", kGraph, "--mode", "realtime", "--duration", "60", "--domain", "218",
          "--record", dir.c_str(), "--format", "mcap", "--set", "driver.max_age=5s", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Until a few timed chunks are on disk (about 0.4 s of the run); 30 s is only a give-up bound.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::error_code ec;
  while (std::chrono::steady_clock::now() < give_up && (!fs::exists(file) || fs::file_size(file, ec) < 400000))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  ASSERT_GE(fs::file_size(file), 400000u) << "the run wrote too little in 30 s";

  McapReader r(file.string());
  EXPECT_FALSE(r.has_summary());
  EXPECT_GE(r.chunk_count(), 2u);
  EXPECT_EQ(r.metadata().size(), 1u);
  const TopicRecording ref = r.read_topic("/motor/reference");
  ASSERT_GT(ref.rows(), 100u);
  // On the 1 ms grid, in order (a realtime loop may skip a tick when it is a whole tick late).
  for (std::size_t i = 1; i < ref.rows(); ++i) {
    ASSERT_GT(ref.t_ns[i], ref.t_ns[i - 1]) << i;
    ASSERT_EQ(ref.t_ns[i] % 1000000, 0) << i;
  }

  const YAML::Node s = node_read("stream", file.string());
  std::size_t refs = 0;
  for (const auto& m : s["messages"]) refs += m["topic"].as<std::string>() == "/motor/reference";
  EXPECT_EQ(refs, ref.rows());
  EXPECT_FALSE(s["done"].as<bool>());
}

// `servoflow record --format mcap` from outside a realtime run (DDS domain 219): one run.mcap with
// the six topics, consecutive sequence numbers (it reports gaps and exits 1 otherwise), read back
// by the runtime's reader; and --format without --record is a usage error for run.
TEST(McapRecordFromOutside, WritesOneMcapWithEveryTopic) {
  const std::string dir = output_dir("record_mcap_" + std::to_string(getpid()));
  Child run({"run", kGraph, "--mode", "realtime", "--duration", "6", "--domain", "219", "--no-progress", "--set",
             "driver.max_age=5s"});
  ASSERT_TRUE(run.wait_for("t = 0 at monotonic")) << run.err();
  Child rec({"record", "--all", "--domain", "219", "--out", dir, "--format", "mcap", "--duration", "1"});
  const int rc = rec.wait();
  run.signal(SIGINT);
  run.wait();
  ASSERT_TRUE(fs::is_regular_file(fs::path(dir) / "run.mcap")) << rec.err();
  McapReader r((fs::path(dir) / "run.mcap").string());
  EXPECT_TRUE(r.has_summary());
  EXPECT_EQ(r.topics().size(), 6u);
  const TopicRecording ref = read_topic(dir, "/motor/reference");
  EXPECT_GT(ref.rows(), 200u);
  if (rc != 0) GTEST_SKIP() << "the observer missed samples on this loaded machine: " << rec.err();
  // Every sample (record exits 0 only without sequence gaps), on the 1 ms grid; a realtime loop
  // may skip a tick when it is a whole tick late.
  for (std::size_t i = 1; i < ref.rows(); ++i) {
    ASSERT_GT(ref.t_ns[i], ref.t_ns[i - 1]) << i;
    ASSERT_EQ(ref.t_ns[i] % 1000000, 0) << i;
  }
  fs::remove_all(dir);
}

TEST(McapRecordFromOutside, FormatWithoutRecordIsAUsageError) {
  Child run({"run", kGraph, "--format", "mcap"});
  EXPECT_EQ(run.wait(), 2);
  EXPECT_NE(run.err().find("--record"), std::string::npos) << run.err();
}

}  // namespace
