// McapReader against McapWriter: the summary, metadata, messages in log-time order, servoflow
// topics decoded into the CSV recording's columns, a file cut short, damaged files.

#include <gtest/gtest.h>

#include <filesystem>
#include <cstring>
#include <fstream>

#include "mcap_reader.hpp"
#include "mcap_test_util.hpp"

namespace fs = std::filesystem;
using namespace servoflow;
using namespace servoflow::test;

namespace {

// The columns a CSV recording of the written stream has, for one topic.
void expect_topic(const Written& w, std::size_t topic, std::size_t rows, const TopicRecording& r) {
  const TopicSpec& spec = w.topics[topic];
  std::vector<std::string> names;
  field_names(spec.type, spec.size, spec.aux, names);
  EXPECT_EQ(r.topic, spec.topic);
  EXPECT_EQ(r.fields, names);
  ASSERT_EQ(r.rows(), rows);
  std::size_t row = 0;
  for (const auto& s : w.samples) {
    if (static_cast<std::size_t>(s.topic) != topic) continue;
    if (row == rows) break;
    EXPECT_EQ(r.t_ns[row], s.stamp_ns);
    for (std::size_t f = 0; f < names.size(); ++f)
      EXPECT_TRUE(same(r.values[f][row], s.values[f])) << spec.topic << " row " << row << " " << names[f];
    ++row;
  }
}

std::size_t rows_of(const Written& w, std::size_t topic, std::size_t first_samples) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < first_samples; ++i) n += static_cast<std::size_t>(w.samples[i].topic) == topic;
  return n;
}

std::string error_of(const std::string& file, const std::string& topic = "") {
  try {
    McapReader r(file);
    if (!topic.empty()) r.read_topic(topic);
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(McapReader, ReadsBackWhatTheWriterWrote) {
  for (McapCompression c : {McapCompression::none, McapCompression::zstd}) {
    std::string file = output_dir(c == McapCompression::zstd ? "reader_zstd" : "reader_none") + "/run.mcap";
    McapWriterOptions opt;
    opt.chunk_size = 4096;
    opt.compression = c;
    McapWriter writer;
    Written w = write_stream(writer, file, opt, 30000000);
    McapReader r(file);
    EXPECT_TRUE(r.has_summary());
    EXPECT_EQ(r.profile(), "ros2");
    EXPECT_EQ(r.chunk_count(), w.chunks.size());
    EXPECT_EQ(r.topics(), (std::vector<std::string>{"/arm/joint_state", "/arm/joint_state_std", "/arm/sensors", "/arm/task_state",
                                                    "/arm/torque"}));
    ASSERT_EQ(r.metadata().size(), 1u);
    EXPECT_EQ(r.metadata()[0].name, "servoflow.run");
    EXPECT_EQ(r.metadata()[0].entries[2], (std::pair<std::string, std::string>{"git_revision", "0123abc-dirty"}));
    std::vector<std::string> topics;
    for (const auto& t : w.topics) topics.push_back(t.topic);
    std::vector<TopicRecording> rec = r.read_topics(topics);
    for (std::size_t i = 0; i < topics.size(); ++i) expect_topic(w, i, rows_of(w, i, w.samples.size()), rec[i]);
    EXPECT_EQ(rec[0].file, file);
  }
}

TEST(McapReader, MessagesComeInLogTimeOrderAcrossChunks) {
  // A recorder that hears topics late: one channel's log times lag the other's by 3 chunks' worth.
  std::string file = output_dir("order") + "/run.mcap";
  McapWriterOptions opt;
  opt.chunk_size = 2048;
  McapWriter w;
  w.open(file, opt);
  std::uint16_t s = w.add_schema("x", "", "");
  std::uint16_t a = w.add_channel(s, "/a", "raw"), b = w.add_channel(s, "/b", "raw");
  std::uint64_t payload = 0;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    w.write_message(a, static_cast<std::uint32_t>(k), k * 10, k * 10, &payload, sizeof payload);
    if (k >= 300) w.write_message(b, static_cast<std::uint32_t>(k), (k - 300) * 10 + 5, 0, &payload, sizeof payload);
  }
  w.close();
  McapReader r(file);
  ASSERT_GT(r.chunk_count(), 10u);
  std::uint64_t last = 0, n = 0, nb = 0;
  r.for_each_message({}, [&](const McapMessageView& m) {
    EXPECT_GE(m.log_time, last);
    last = m.log_time;
    ++n;
    nb += m.channel == b;
  });
  EXPECT_EQ(n, 1700u);
  EXPECT_EQ(nb, 700u);
  std::uint64_t only_b = 0;
  r.for_each_message({b}, [&](const McapMessageView& m) {
    EXPECT_EQ(m.channel, b);
    EXPECT_EQ(m.log_time, only_b * 10 + 5);
    ++only_b;
  });
  EXPECT_EQ(only_b, 700u);
}

TEST(McapReader, ScansAFileCutShort) {
  std::string dir = output_dir("reader_cut");
  McapWriterOptions opt;
  opt.chunk_size = 4096;
  opt.compression = McapCompression::zstd;
  McapWriter writer;
  Written w = write_stream(writer, dir + "/run.mcap", opt, 30000000, false);
  ASSERT_GT(w.chunks.size(), 6u);
  std::size_t complete = 0;
  for (std::size_t i = 0; i < 5; ++i) complete += w.chunks[i].messages;
  fs::copy_file(dir + "/run.mcap", dir + "/cut.mcap");
  fs::resize_file(dir + "/cut.mcap", w.chunks[5].offset + 17);
  McapReader r(dir + "/cut.mcap");
  EXPECT_FALSE(r.has_summary());
  EXPECT_EQ(r.chunk_count(), 5u);
  ASSERT_EQ(r.metadata().size(), 1u);
  for (std::size_t i = 0; i < w.topics.size(); ++i) expect_topic(w, i, rows_of(w, i, complete), r.read_topic(w.topics[i].topic));
}

TEST(McapReader, DamagedOrForeignFilesSayWhat) {
  std::string dir = output_dir("damaged");
  {
    std::ofstream(dir + "/text.mcap") << "t,seq,value.0\n0,1,2\n";
  }
  EXPECT_NE(error_of(dir + "/text.mcap").find("text.mcap: byte 0: not an MCAP file"), std::string::npos) << error_of(dir + "/text.mcap");
  EXPECT_NE(error_of(dir + "/missing.mcap").find("cannot read"), std::string::npos);

  McapWriterOptions opt;
  opt.chunk_size = 4096;
  McapWriter writer;
  Written w = write_stream(writer, dir + "/run.mcap", opt, 20000000, false);
  EXPECT_NE(error_of(dir + "/run.mcap", "/arm/torqe").find("topic /arm/torqe was not recorded; did you mean '/arm/torque'?"),
            std::string::npos)
      << error_of(dir + "/run.mcap", "/arm/torqe");
  // One flipped byte inside the third chunk's records: its CRC says so.
  fs::copy_file(dir + "/run.mcap", dir + "/flipped.mcap");
  {
    std::fstream f(dir + "/flipped.mcap", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(w.chunks[2].offset + w.chunks[2].length - 10));
    f.put('\x5a');
  }
  std::string e = error_of(dir + "/flipped.mcap", "/arm/torque");
  EXPECT_NE(e.find("byte " + std::to_string(w.chunks[2].offset) + ": chunk CRC mismatch"), std::string::npos) << e;
}

// flush() with the writer thread: when it returns, every message so far is in the file, and a
// reader of the file as it is (no summary yet) gets them all.
TEST(McapReader, FlushWritesEverythingHandedOver) {
  std::string file = output_dir("flush") + "/run.mcap";
  McapWriterOptions opt;
  opt.chunk_size = 4096;
  opt.background = true;
  McapWriter w;
  w.open(file, opt);
  std::uint16_t s = w.add_schema("x", "", "");
  std::uint16_t a = w.add_channel(s, "/a", "raw");
  for (std::uint64_t k = 0; k < 5000; ++k) {
    w.write_message(a, static_cast<std::uint32_t>(k), k, k, &k, sizeof k);
    if (k % 1000 == 999) {
      w.flush();
      McapReader r(file);
      EXPECT_FALSE(r.has_summary());
      std::uint64_t n = 0;
      r.for_each_message({}, [&](const McapMessageView& m) {
        std::uint64_t v;
        std::memcpy(&v, m.data, 8);
        EXPECT_EQ(v, n);
        ++n;
      });
      EXPECT_EQ(n, k + 1);
    }
  }
  w.close();
  EXPECT_EQ(McapReader(file).chunk_count(), w.chunks().size());
}
