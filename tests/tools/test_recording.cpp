// The recording reader (servoflow/recording.hpp): exact time stamps, malformed files, and the
// time-stamp join every error metric and error plot uses, on hand-made CSVs whose answers are
// known by construction.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>

#include "servoflow/recording.hpp"

namespace fs = std::filesystem;
using servoflow::RecordingError;
using servoflow::TopicRecording;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  fs::path dir = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "recording";
  fs::create_directories(dir);
  fs::path f = dir / name;
  std::ofstream(f) << text;
  return f;
}

TEST(Recording, ReadsTheRecorderFormatWithExactStamps) {
  fs::path f = write("a.b.csv",
                     "t,seq,position.0,velocity.0\n"
                     "0.000000000,0,1.5,-2\n"
                     "0.000100000,1,nan,1e-300\n"
                     "12.345678901,2,-inf,3\n");
  TopicRecording r = TopicRecording::read(f.string());
  EXPECT_EQ(r.topic, "/a/b");
  ASSERT_EQ(r.rows(), 3u);
  EXPECT_EQ(r.t_ns[0], 0);
  EXPECT_EQ(r.t_ns[1], 100000);
  EXPECT_EQ(r.t_ns[2], 12345678901);
  EXPECT_EQ(r.seq, (std::vector<std::uint64_t>{0, 1, 2}));
  ASSERT_EQ(r.fields, (std::vector<std::string>{"position.0", "velocity.0"}));
  EXPECT_EQ(r.column("position.0")[0], 1.5);
  EXPECT_TRUE(std::isnan(r.column("position.0")[1]));
  EXPECT_EQ(r.column("velocity.0")[1], 1e-300);
  EXPECT_EQ(r.column("position.0")[2], -std::numeric_limits<double>::infinity());
}

TEST(Recording, OtherTimeSpellingsAreRoundedToNanoseconds) {
  fs::path f = write("other.csv", "t,value.0\n1e-3,1\n0.0000000015,2\n");
  TopicRecording r = TopicRecording::read(f.string());
  EXPECT_EQ(r.t_ns, (std::vector<std::int64_t>{1000000, 2}));
  EXPECT_EQ(r.fields, std::vector<std::string>{"value.0"});  // no seq column: every column after t
  EXPECT_TRUE(r.seq.empty());
}

TEST(Recording, MalformedFilesNameTheLine) {
  fs::path f = write("bad.csv", "t,seq,value.0\n0.1,0,1\n0.2,1,x\n");
  try {
    TopicRecording::read(f.string());
    FAIL();
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3: column value.0 is not a number: 'x'"), std::string::npos) << e.what();
  }
  fs::path g = write("short.csv", "t,seq,value.0,value.1\n0.1,0,1\n");
  EXPECT_THROW(TopicRecording::read(g.string()), RecordingError);
  fs::path h = write("nohead.csv", "time,value\n");
  EXPECT_THROW(TopicRecording::read(h.string()), RecordingError);
}

TEST(Recording, MissingTopicsAndFieldsListWhatExists) {
  fs::path dir = write("two_link.plant_state.csv", "t,seq,position.0\n0,0,1\n").parent_path();
  try {
    servoflow::read_topic(dir.string(), "/two_link/plant_stat");
    FAIL();
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean '/two_link/plant_state'?"), std::string::npos) << e.what();
  }
  TopicRecording r = servoflow::read_topic(dir.string(), "/two_link/plant_state");
  try {
    r.column("positon.0");
    FAIL();
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("no field 'positon.0'; did you mean 'position.0'? valid: position.0"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(servoflow::topic_file_name("/motor/voltage"), "motor.voltage.csv");
  EXPECT_EQ(servoflow::topic_from_file_name("motor.voltage.csv"), "/motor/voltage");
}

// Reference at 1 ms, measured every 3 ms starting at 2 ms: each reference sample takes the
// latest measured sample at or before it; the reference samples before 2 ms are skipped.
TEST(Recording, ErrorJoinTakesTheLatestMeasuredSampleAtOrBefore) {
  TopicRecording ref, meas;
  for (int k = 0; k <= 10; ++k) ref.t_ns.push_back(k * 1000000);
  ref.fields = {"p"};
  ref.values = {{}};
  for (int k = 0; k <= 10; ++k) ref.values[0].push_back(100.0 * k);
  meas.fields = {"p"};
  meas.values = {{}};
  for (int k = 2; k <= 10; k += 3) {
    meas.t_ns.push_back(k * 1000000);
    meas.values[0].push_back(static_cast<double>(k));  // at 2, 5, 8 ms
  }
  servoflow::ErrorSeries e = servoflow::tracking_error(meas, "p", ref, "p");
  ASSERT_EQ(e.t_ns.size(), 9u);  // 2..10 ms
  for (std::size_t i = 0; i < e.t_ns.size(); ++i) {
    int k = static_cast<int>(e.t_ns[i] / 1000000);
    int held = k >= 8 ? 8 : k >= 5 ? 5 : 2;
    EXPECT_EQ(e.error[i], 100.0 * k - held) << "at " << k << " ms";
  }
}

}  // namespace
