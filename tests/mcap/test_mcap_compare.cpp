// compare and replay read MCAP through open_recording: a file (or a folder holding one) gives the
// same topics, seq and values as the writer wrote, and the graph's name from the run metadata.

#include <gtest/gtest.h>

#include <filesystem>

#include "mcap_reader.hpp"
#include "mcap_test_util.hpp"
#include "servoflow/compare.hpp"

namespace fs = std::filesystem;
using namespace servoflow;

TEST(McapRecordingSource, CompareAndReplayReadMcapLikeCsv) {
  const fs::path dir = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "mcap_source";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = (dir / "run.mcap").string();
  McapWriter writer;
  const test::Written w = test::write_stream(writer, file, McapWriterOptions{}, 20000000, false);

  for (const std::string& path : {file, dir.string()}) {
    const RecordingSource src = open_recording(path);
    EXPECT_EQ(src.format, "mcap");
    EXPECT_EQ(src.file, file);
    EXPECT_EQ(src.graph, "arm");  // the `graph:` key of the resolved graph in servoflow.run
    EXPECT_EQ(src.topics, (std::vector<std::string>{"/arm/joint_state", "/arm/sensors", "/arm/task_state", "/arm/torque"}));
  }
  const RecordingSource src = open_recording(file);
  const TopicRecording torque = src.read("/arm/torque");
  std::vector<std::uint64_t> seq;
  for (const auto& s : w.samples)
    if (w.topics[static_cast<std::size_t>(s.topic)].topic == "/arm/torque") seq.push_back(s.seq);
  ASSERT_FALSE(seq.empty());
  EXPECT_EQ(torque.seq, seq);

  // Against itself: every sample paired, nothing differs (NaN = NaN, -inf = -inf in the stream).
  const Comparison same = compare_recordings(src, src, {});
  EXPECT_FALSE(same.failed());
  std::size_t paired = 0;
  for (const auto& t : same.topics) paired += t.paired;
  EXPECT_EQ(paired, w.samples.size());
}
