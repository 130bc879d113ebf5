// The recorder's flushing: rows reach the file from the background thread without close(), in
// whole lines, in order, and close() writes the rest. Waits are bounded polls on the file (the
// flusher is a thread), never fixed sleeps; nothing asserts how fast the thread was.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "recorder.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace servoflow;

namespace {

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("servoflow_rec_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Slot<ActuatorCommand> command(std::uint64_t seq) {
  Slot<ActuatorCommand> s;
  s.value.value.resize(2);
  s.value.value << 0.5 * static_cast<double>(seq), -1.0;
  s.seq = seq;
  s.stamp_ns = static_cast<std::int64_t>(seq) * 1'000'000;
  return s;
}

// Every line complete, rows numbered 1..n in order.
std::size_t check_whole_rows(const fs::path& file) {
  const std::string text = servoflow::test::slurp(file);
  EXPECT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "torn last line";
  auto csv = servoflow::test::read_csv(file);
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    EXPECT_EQ(csv.rows[i].size(), 4u);
    EXPECT_EQ(csv.rows[i][1], static_cast<double>(i + 1));
  }
  return csv.rows.size();
}

TEST(Recorder, HeaderIsOnDiskAtOnce) {
  const fs::path dir = temp_dir("header");
  Recorder r(dir.string());
  r.add_topic("/a/b", MessageType::actuator_command, 2, 0);
  EXPECT_EQ(servoflow::test::slurp(dir / "a.b.csv"), "t,seq,value.0,value.1\n");
}

TEST(Recorder, RowsReachTheFileWithoutCloseInWholeLines) {
  const fs::path dir = temp_dir("flush");
  Recorder r(dir.string());
  const int s = r.add_topic("/cmd", MessageType::actuator_command, 2, 0);
  std::uint64_t seq = 0;
  for (; seq < 1000; ++seq) r.append(s, command(seq + 1));
  // The owner keeps ticking (service) until the thread has written what it was handed.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::size_t on_disk = 0;
  while (on_disk < 1000 && std::chrono::steady_clock::now() < deadline) {
    r.service();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // a tick of the owner's loop
    if (fs::file_size(dir / "cmd.csv") > 22) on_disk = check_whole_rows(dir / "cmd.csv");
  }
  EXPECT_EQ(on_disk, 1000u);
  for (; seq < 1500; ++seq) r.append(s, command(seq + 1));
  r.close();
  EXPECT_EQ(check_whole_rows(dir / "cmd.csv"), 1500u);
  EXPECT_EQ(r.error(), "");
}

TEST(Recorder, ABigBufferIsHandedOverBeforeTheInterval) {
  const fs::path dir = temp_dir("big");
  FlushPolicy p;
  p.interval = std::chrono::milliseconds(60'000);  // never by time in this test
  p.hand_over_bytes = 1000;
  Recorder r(dir.string(), p);
  const int s = r.add_topic("/cmd", MessageType::actuator_command, 2, 0);
  for (std::uint64_t seq = 1; seq <= 100; ++seq) r.append(s, command(seq));
  r.service();  // > 1000 bytes buffered: handed over now, the thread woken
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (fs::file_size(dir / "cmd.csv") <= 22 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(check_whole_rows(dir / "cmd.csv"), 100u);
}

TEST(Recorder, CloseWritesEverythingInOrderAcrossStreams) {
  const fs::path dir = temp_dir("close");
  Recorder r(dir.string());
  const int a = r.add_topic("/a", MessageType::actuator_command, 2, 0);
  for (std::uint64_t seq = 1; seq <= 300; ++seq) {
    r.append(a, command(seq));
    r.service();
  }
  const int b = r.add_topic("/b", MessageType::actuator_command, 2, 0);  // added mid-run, as servoflow record does
  for (std::uint64_t seq = 1; seq <= 200; ++seq) {
    r.append(b, command(seq));
    r.append(a, command(300 + seq));
    r.service();
  }
  r.close();
  EXPECT_EQ(check_whole_rows(dir / "a.csv"), 500u);
  EXPECT_EQ(check_whole_rows(dir / "b.csv"), 200u);
}

}  // namespace
