// What the MCAP writer and the CDR encoder produce, read back by independent readers: Foxglove's
// @mcap/core (indexed and streaming), @foxglove/rosmsg (the ros2msg schemas) and
// @foxglove/rosmsg2-serialization (the CDR payloads), in Node.js. Every message's values, times
// and header, the metadata, the attachment and the summary are compared with what was written.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "mcap_test_util.hpp"

namespace fs = std::filesystem;
using namespace servoflow;
using namespace servoflow::test;

namespace {

// Every message the reader printed against the written samples (in the order given).
void expect_messages(const Written& w, const std::vector<const Sample*>& expected, const YAML::Node& messages,
                     bool std_copies) {
  std::size_t std_seen = 0, k = 0;
  for (const auto& m : messages) {
    const std::string topic = m["topic"].as<std::string>();
    if (topic == "/arm/joint_state_std") {
      // The servoflow JointState bytes decoded as sensor_msgs/msg/JointState: the prefix.
      ++std_seen;
      EXPECT_TRUE(m["trailingBytes"].as<bool>());
      EXPECT_FALSE(m["value"]["acceleration"].IsDefined());
      EXPECT_EQ(m["value"]["position"].size(), 3u);
      continue;
    }
    ASSERT_LT(k, expected.size()) << "more messages than written";
    const Sample& s = *expected[k++];
    const TopicSpec& spec = w.topics[static_cast<std::size_t>(s.topic)];
    SCOPED_TRACE(spec.topic + " seq " + std::to_string(s.seq));
    ASSERT_EQ(topic, spec.topic);
    EXPECT_EQ(m["sequence"].as<std::uint64_t>(), s.seq);
    EXPECT_EQ(u64(m["logTime"]), static_cast<std::uint64_t>(s.stamp_ns));
    EXPECT_EQ(u64(m["publishTime"]), s.publish_ns);
    const YAML::Node v = m["value"];
    ASSERT_TRUE(v.IsMap());
    EXPECT_FALSE(m["trailingBytes"].as<bool>());
    EXPECT_TRUE(m["reencodedEqual"].as<bool>()) << "rosmsg2-serialization re-encodes other bytes";
    EXPECT_EQ(v["header"]["stamp"]["sec"].as<std::int64_t>() * 1000000000 + v["header"]["stamp"]["nanosec"].as<std::int64_t>(),
              s.stamp_ns);
    EXPECT_EQ(v["header"]["frame_id"].as<std::string>(), "");
    EXPECT_EQ(u64(v["seq"]), s.seq);
    EXPECT_EQ(v["source"].as<std::string>(), spec.source);
    if (spec.type == MessageType::actuator_command) {
      EXPECT_EQ(v["unit"].as<std::string>(), spec.unit);
    }
    if (spec.type == MessageType::joint_state) {
      ASSERT_EQ(v["name"].size(), static_cast<std::size_t>(spec.size));
      for (int i = 0; i < spec.size; ++i) EXPECT_EQ(v["name"][i].as<std::string>(), std::to_string(i));
    }
    std::vector<double> got = flatten(spec.type, v);
    ASSERT_EQ(got.size(), s.values.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(same(got[i], s.values[i])) << "value " << i << ": " << got[i] << " vs " << s.values[i];
  }
  EXPECT_EQ(k, expected.size()) << "fewer messages than written";
  if (std_copies) {
    EXPECT_GT(std_seen, 0u);
  }
}

// Samples ordered by log time, ties in write order (how an indexed reader returns them).
std::vector<const Sample*> by_log_time(const Written& w) {
  std::vector<const Sample*> v;
  for (const auto& s : w.samples) v.push_back(&s);
  std::stable_sort(v.begin(), v.end(), [](const Sample* a, const Sample* b) { return a->stamp_ns < b->stamp_ns; });
  return v;
}

void check_indexed(McapCompression compression, const std::string& name, bool background = false) {
  std::string file = output_dir(name) + "/run.mcap";
  McapWriterOptions opt;
  opt.chunk_size = 8 * 1024;  // several chunks
  opt.compression = compression;
  opt.background = background;
  opt.max_pending = 1;  // the caller waits for the writer thread, often
  McapWriter writer;
  Written w = write_stream(writer, file, opt, 40000000, true);
  ASSERT_GT(w.chunks.size(), 3u);
  YAML::Node j = node_read("indexed", file);

  EXPECT_EQ(j["header"]["profile"].as<std::string>(), "ros2");
  EXPECT_EQ(j["header"]["library"].as<std::string>(), "servoflow");
  const YAML::Node st = j["statistics"];
  std::size_t std_count = 0;
  for (const auto& s : w.samples) std_count += s.topic == 0;
  EXPECT_EQ(u64(st["messageCount"]), w.samples.size() + std_count);
  EXPECT_EQ(st["schemaCount"].as<int>(), 5);
  EXPECT_EQ(st["channelCount"].as<int>(), 5);
  EXPECT_EQ(st["metadataCount"].as<int>(), 1);
  EXPECT_EQ(st["chunkCount"].as<std::size_t>(), w.chunks.size());
  EXPECT_EQ(u64(st["messageStartTime"]), 0u);
  EXPECT_EQ(u64(st["messageEndTime"]), 40000000u);
  EXPECT_EQ(j["chunkIndexes"].as<std::size_t>(), w.chunks.size());
  EXPECT_EQ(j["chunkCompression"][0].as<std::string>(), compression == McapCompression::zstd ? "zstd" : "");
  EXPECT_EQ(u64(j["dataSectionCrc"]), u64(j["dataSectionCrcComputed"]));
  std::map<std::string, std::uint64_t> per_topic;
  for (const auto& s : w.samples) ++per_topic[w.topics[static_cast<std::size_t>(s.topic)].topic];
  for (const auto& c : j["channels"]) {
    const std::string topic = c["topic"].as<std::string>();
    EXPECT_EQ(c["messageEncoding"].as<std::string>(), "cdr");
    std::uint64_t n = u64(st["channelMessageCounts"][std::to_string(c["id"].as<int>())]);
    EXPECT_EQ(n, topic == "/arm/joint_state_std" ? std_count : per_topic[topic]) << topic;
  }
  for (std::size_t i = 0; i < w.topics.size(); ++i) {
    const YAML::Node c = j["channels"][i];
    EXPECT_EQ(c["topic"].as<std::string>(), w.topics[i].topic);
    EXPECT_EQ(c["metadata"]["unit"].as<std::string>(), w.topics[i].unit);
    EXPECT_EQ(j["schemas"][i]["name"].as<std::string>(), ros2_type_name(w.topics[i].type));
    EXPECT_EQ(j["schemas"][i]["encoding"].as<std::string>(), "ros2msg");
    EXPECT_EQ(j["schemas"][i]["data"].as<std::string>(), ros2msg_definition(w.topics[i].type));
  }
  ASSERT_EQ(j["metadata"].size(), 1u);
  EXPECT_EQ(j["metadata"][0]["name"].as<std::string>(), "servoflow.run");
  EXPECT_EQ(j["metadata"][0]["entries"]["graph"].as<std::string>(), "graph: arm\nnodes: {}\n");
  EXPECT_EQ(j["metadata"][0]["entries"]["git_revision"].as<std::string>(), "0123abc-dirty");
  EXPECT_EQ(j["metadata"][0]["entries"]["command_line"].as<std::string>(), "servoflow run arm.yaml --record out");
  expect_messages(w, by_log_time(w), j["messages"], true);
}

}  // namespace

TEST(McapNode, IndexedReaderGetsEverythingUncompressed) { check_indexed(McapCompression::none, "indexed_none"); }

TEST(McapNode, IndexedReaderGetsEverythingZstd) { check_indexed(McapCompression::zstd, "indexed_zstd"); }

TEST(McapNode, IndexedReaderGetsEverythingFromTheWriterThread) {
  check_indexed(McapCompression::zstd, "indexed_background", true);
}

TEST(McapNode, AttachmentsAndAnEmptyFile) {
  std::string dir = output_dir("attachment");
  {
    McapWriter w;
    w.open(dir + "/a.mcap");
    w.write_attachment("graph.yaml", "application/yaml", 5, 6, "graph: x\n");
    w.close();
    McapWriter e;
    e.open(dir + "/empty.mcap");
    e.close();
  }
  YAML::Node j = node_read("indexed", dir + "/a.mcap");
  ASSERT_EQ(j["attachments"].size(), 1u);
  EXPECT_EQ(j["attachments"][0]["name"].as<std::string>(), "graph.yaml");
  EXPECT_EQ(j["attachments"][0]["mediaType"].as<std::string>(), "application/yaml");
  EXPECT_EQ(u64(j["attachments"][0]["logTime"]), 5u);
  EXPECT_EQ(u64(j["attachments"][0]["createTime"]), 6u);
  EXPECT_EQ(j["attachments"][0]["data"].as<std::string>(), "graph: x\n");
  EXPECT_EQ(j["statistics"]["attachmentCount"].as<int>(), 1);
  YAML::Node e = node_read("indexed", dir + "/empty.mcap");
  EXPECT_EQ(e["messages"].size(), 0u);
  EXPECT_EQ(u64(e["statistics"]["messageCount"]), 0u);
}

// A file cut in the middle of a chunk: the streaming reader gets every message of the complete
// chunks before it, in file order, and the metadata written first.
TEST(McapNode, StreamingReaderReadsACutFileUpToItsLastCompleteChunk) {
  std::string dir = output_dir("cut");
  McapWriterOptions opt;
  opt.chunk_size = 8 * 1024;
  opt.compression = McapCompression::zstd;
  McapWriter writer;
  Written w = write_stream(writer, dir + "/run.mcap", opt, 40000000, false);
  ASSERT_GT(w.chunks.size(), 4u);
  const McapChunkInfo& c = w.chunks[3];
  fs::copy_file(dir + "/run.mcap", dir + "/cut.mcap");
  fs::resize_file(dir + "/cut.mcap", c.offset + c.length / 2);
  std::size_t complete = 0;
  for (std::size_t i = 0; i < 3; ++i) complete += w.chunks[i].messages;

  YAML::Node j = node_read("stream", dir + "/cut.mcap");
  EXPECT_FALSE(j["done"].as<bool>());
  std::vector<const Sample*> expected;
  for (std::size_t i = 0; i < complete; ++i) expected.push_back(&w.samples[i]);
  expect_messages(w, expected, j["messages"], false);
  ASSERT_EQ(j["metadata"].size(), 1u);
  EXPECT_EQ(j["metadata"][0]["entries"]["git_revision"].as<std::string>(), "0123abc-dirty");
}

// The real thing: a writer process killed with SIGKILL with a chunk open. Chunks are written as
// they close, so the file holds every message of the chunks closed before the kill.
TEST(McapNode, FileOfAWriterKilledBySigkillIsReadable) {
  std::string dir = output_dir("sigkill");
  McapWriterOptions opt;
  opt.chunk_size = 8 * 1024;
  const std::size_t kill_after = 700;
  // Where the chunks close is deterministic: the same stream in this process tells.
  std::size_t closed = 0;
  {
    McapWriter probe;
    Written p = write_stream(probe, dir + "/probe.mcap", opt, 200000000, false, kill_after);
    ASSERT_EQ(p.samples.size(), kill_after);  // the stream is longer: the writer is still open
    for (const auto& c : probe.chunks()) closed += c.messages;
  }
  ASSERT_GT(closed, 0u);
  ASSERT_LT(closed, kill_after);  // the kill comes with a chunk open
  pid_t pid = fork();
  if (pid == 0) {
    McapWriter w;
    write_stream(w, dir + "/killed.mcap", opt, 200000000, false, kill_after);
    ::raise(SIGKILL);
    _exit(3);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

  YAML::Node j = node_read("stream", dir + "/killed.mcap");
  EXPECT_FALSE(j["done"].as<bool>());
  McapWriter reference;
  Written w = write_stream(reference, dir + "/reference.mcap", opt, 200000000, false);
  std::vector<const Sample*> expected;
  for (std::size_t i = 0; i < closed; ++i) expected.push_back(&w.samples[i]);
  expect_messages(w, expected, j["messages"], false);
}
