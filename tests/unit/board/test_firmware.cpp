// The board's reference behaviour on simulated time: configuration, commands, watchdog, feedback.

#include <gtest/gtest.h>

#include <board/board_firmware.hpp>
#include <board/frame_parser.hpp>
#include <board/protocol.hpp>

#include <string>
#include <vector>

namespace {

using namespace servoflow::board;
using Bytes = std::vector<std::uint8_t>;

// Drives a BoardFirmware as a host would, collecting what it sends.
struct Bench {
  explicit Bench(BoardCapabilities caps = {3, 2, 1000000}) : fw(caps) {}

  template <class Msg> void send(const Msg& m, std::uint64_t t) {
    std::uint8_t buf[kMaxFrameSize];
    const std::size_t n = encode(m, buf, sizeof buf);
    ASSERT_GT(n, 0u);
    fw.receive(buf, n, t);
    drain();
  }
  void at(std::uint64_t t) {
    fw.update(t);
    if (fw.feedback_due(t)) fw.send_feedback(sample, t);
    drain();
  }
  void drain() {
    std::uint8_t buf[kMaxFrameSize];
    std::size_t n;
    while (fw.pop_frame(buf, sizeof buf, n))
      parser.feed(buf, n, [&](const FrameView& f) {
        if (f.type == static_cast<std::uint8_t>(MsgType::feedback)) {
          FeedbackMsg m;
          EXPECT_EQ(decode(f, m), DecodeStatus::ok);
          feedback.push_back(m);
        } else if (f.type == static_cast<std::uint8_t>(MsgType::config_ack)) {
          ConfigAckMsg a;
          EXPECT_EQ(decode(f, a), DecodeStatus::ok);
          acks.push_back(a);
        } else if (f.type == static_cast<std::uint8_t>(MsgType::error)) {
          ErrorMsg e;
          EXPECT_EQ(decode(f, e), DecodeStatus::ok);
          errors.push_back(e);
        } else if (f.type == static_cast<std::uint8_t>(MsgType::heartbeat)) {
          HeartbeatMsg h;
          EXPECT_EQ(decode(f, h), DecodeStatus::ok);
          heartbeats.push_back(h);
        }
      });
  }
  CommandMsg command(std::uint32_t seq, std::vector<std::int16_t> duty) {
    CommandMsg c;
    c.seq = seq;
    c.channels = static_cast<std::uint8_t>(duty.size());
    for (std::size_t i = 0; i < duty.size(); ++i) c.duty[i] = duty[i];
    return c;
  }
  ConfigMsg config(int channels = 2, int hz = 1000, int watchdog_ms = 50) {
    ConfigMsg c;
    c.channels = static_cast<std::uint8_t>(channels);
    c.feedback_hz = static_cast<std::uint16_t>(hz);
    c.watchdog_ms = static_cast<std::uint16_t>(watchdog_ms);
    c.config_id = 11;
    return c;
  }

  BoardFirmware fw;
  SensorSample sample;
  FrameParser parser;
  std::vector<FeedbackMsg> feedback;
  std::vector<ConfigAckMsg> acks;
  std::vector<ErrorMsg> errors;
  std::vector<HeartbeatMsg> heartbeats;
};

TEST(BoardFirmware, AnswersConfigWithAckAndStreamsFeedback) {
  Bench b;
  b.send(b.config(2, 1000), 10);
  ASSERT_EQ(b.acks.size(), 1u);
  EXPECT_EQ(b.acks[0].config_id, 11u);
  EXPECT_EQ(b.acks[0].board_channels, 3);
  b.sample.encoder[1] = -42;
  for (std::uint64_t t = 10; t <= 10 + 5000; t += 100) b.at(t);  // 5 ms at 1 kHz
  ASSERT_EQ(b.feedback.size(), 5u);
  EXPECT_EQ(b.feedback[0].time_us, 1010u);
  EXPECT_EQ(b.feedback[4].counter, 4);
  EXPECT_EQ(b.feedback[4].encoder[1], -42);
  EXPECT_TRUE(b.feedback[0].status & status::kConfigured);
  EXPECT_EQ(b.feedback[0].channels, 2);
}

TEST(BoardFirmware, RefusesConfigsItCannotHonour) {
  Bench b;
  b.send(b.config(4), 0);  // 4 channels on a 3-channel board
  ASSERT_EQ(b.errors.size(), 1u);
  EXPECT_EQ(b.errors[0].code, static_cast<std::uint8_t>(ErrorCode::bad_config));
  EXPECT_STREQ(b.errors[0].text.data(), "channels 4: board has 1..3");
  EXPECT_FALSE(b.fw.configured());

  // 1 kHz of 3-channel FEEDBACK (43 bytes) is 430 kbit/s: too much for 115200 baud.
  Bench slow({3, 0, 115200});
  slow.send(slow.config(3, 1000), 0);
  ASSERT_EQ(slow.errors.size(), 1u);
  EXPECT_EQ(slow.errors[0].code, static_cast<std::uint8_t>(ErrorCode::link_budget));
  slow.send(slow.config(3, 200), 0);  // 86 kbit/s: fits
  EXPECT_EQ(slow.acks.size(), 1u);

  ConfigMsg v = b.config();
  v.version = 3;
  b.send(v, 0);
  EXPECT_EQ(b.errors.back().code, static_cast<std::uint8_t>(ErrorCode::bad_version));
  EXPECT_EQ(b.errors.back().detail, 3u);  // the host falls back when detail is what it asked
  b.send(b.config(2, 1000, 0), 0);
  EXPECT_EQ(b.errors.back().code, static_cast<std::uint8_t>(ErrorCode::bad_config));
}

TEST(BoardFirmware, AppliesValidCommandsAndRejectsBadOnes) {
  Bench b;
  b.send(b.command(1, {100, 200}), 0);  // before CONFIG
  EXPECT_EQ(b.errors.back().code, static_cast<std::uint8_t>(ErrorCode::not_configured));
  b.send(b.config(2), 0);
  b.send(b.command(1, {1500, -2500}), 100);
  EXPECT_EQ(b.fw.outputs()[0], 1500);
  EXPECT_EQ(b.fw.outputs()[1], -2500);
  b.send(b.command(2, {1, 2, 3}), 200);  // wrong channel count
  EXPECT_EQ(b.errors.back().code, static_cast<std::uint8_t>(ErrorCode::bad_channel_count));
  b.send(b.command(3, {0, 10001}), 300);  // out of range: whole command refused
  EXPECT_EQ(b.errors.back().code, static_cast<std::uint8_t>(ErrorCode::duty_out_of_range));
  EXPECT_EQ(b.errors.back().detail, 3u);
  EXPECT_EQ(b.fw.outputs()[0], 1500);  // the last valid command still holds
  b.at(1000);
  ASSERT_FALSE(b.feedback.empty());
  EXPECT_EQ(b.feedback.back().last_command_seq, 1u);
  EXPECT_TRUE(b.feedback.back().status & status::kCommandRejected);
  EXPECT_EQ(b.feedback.back().applied[1], -2500);
  EXPECT_EQ(b.fw.counters(0).commands_rejected, 3u);
}

TEST(BoardFirmware, WatchdogZeroesOutputsAtTheTimeoutAndClearsOnTheNextCommand) {
  Bench b;
  b.send(b.config(2, 1000, 50), 0);
  b.send(b.command(1, {3000, -3000}), 1000);
  b.at(50999);  // 49.999 ms after the command
  EXPECT_EQ(b.fw.outputs()[0], 3000);
  EXPECT_FALSE(b.fw.status() & status::kWatchdogTripped);
  b.at(51000);  // exactly 50 ms
  EXPECT_EQ(b.fw.outputs()[0], 0);
  EXPECT_EQ(b.fw.outputs()[1], 0);
  EXPECT_TRUE(b.fw.status() & status::kWatchdogTripped);
  FirmwareEvent e;
  bool tripped = false;
  while (b.fw.pop_event(e))
    if (e.kind == FirmwareEvent::Kind::watchdog_tripped) {
      tripped = true;
      EXPECT_EQ(e.time_us - e.last_command_us, 50000u);
      EXPECT_EQ(e.seq, 1u);
      // Every channel that was driven, with its duty.
      EXPECT_STREQ(e.text.data(),
                   "no valid COMMAND for 50.0 ms (timeout 50 ms, last seq 1); outputs zero (ch0 was 3000, ch1 was -3000)");
    }
  EXPECT_TRUE(tripped);
  b.at(52000);
  EXPECT_TRUE(b.feedback.back().status & status::kWatchdogTripped);
  EXPECT_EQ(b.feedback.back().applied[0], 0);

  // A rejected command does not feed the watchdog; a valid one clears the trip.
  b.send(b.command(2, {20000, 0}), 53000);
  EXPECT_TRUE(b.fw.status() & status::kWatchdogTripped);
  b.send(b.command(3, {500, 600}), 54000);
  EXPECT_FALSE(b.fw.status() & status::kWatchdogTripped);
  EXPECT_EQ(b.fw.outputs()[1], 600);
  EXPECT_EQ(b.fw.counters(0).watchdog_trips, 1u);
  // Re-armed from the new command: trips again exactly 50 ms later.
  EXPECT_LE(b.fw.next_deadline_us(), 104000u);
  b.at(103999);
  EXPECT_EQ(b.fw.outputs()[1], 600);
  b.at(104000);
  EXPECT_EQ(b.fw.outputs()[1], 0);
  EXPECT_EQ(b.fw.counters(0).watchdog_trips, 2u);
}

TEST(BoardFirmware, AcksInTheConfigsVersionWithTheEncoderResolutions) {
  BoardCapabilities caps{3, 0, 1000000};
  caps.counts_per_rev = {2400, 4096, 0};
  Bench b(caps);
  b.send(b.config(2), 0);  // version 2 (the default)
  ASSERT_EQ(b.acks.size(), 1u);
  EXPECT_EQ(b.acks[0].version, 2);
  EXPECT_EQ(b.acks[0].board_channels, 3);
  EXPECT_EQ(b.acks[0].counts_per_rev[0], 2400u);
  EXPECT_EQ(b.acks[0].counts_per_rev[1], 4096u);
  EXPECT_EQ(b.acks[0].counts_per_rev[2], 0u);
  ConfigMsg v1 = b.config(2);
  v1.version = 1;  // an older host: answered in its layout, without resolutions
  b.send(v1, 1000);
  ASSERT_EQ(b.acks.size(), 2u);
  EXPECT_EQ(b.acks[1].version, 1);
  EXPECT_EQ(b.acks[1].counts_per_rev[0], 0u);
}

TEST(BoardFirmware, AWatchdogTripWithNothingDrivenSaysSo) {
  Bench b;
  b.send(b.config(2, 1000, 20), 0);
  b.at(20000);
  FirmwareEvent e;
  bool tripped = false;
  while (b.fw.pop_event(e))
    if (e.kind == FirmwareEvent::Kind::watchdog_tripped) {
      tripped = true;
      EXPECT_NE(std::string(e.text.data()).find("outputs zero (no channel was driven)"), std::string::npos) << e.text.data();
    }
  EXPECT_TRUE(tripped);
}

TEST(BoardFirmware, SyncModeAnswersEachCommandWithFeedback) {
  Bench b;
  b.send(b.config(1, 0, 100), 0);
  b.at(5000);
  EXPECT_TRUE(b.feedback.empty());
  b.send(b.command(1, {100}), 6000);
  b.at(6000);
  b.at(7000);
  ASSERT_EQ(b.feedback.size(), 1u);
  EXPECT_EQ(b.feedback[0].last_command_seq, 1u);
  EXPECT_EQ(b.feedback[0].time_us, 6000u);
}

TEST(BoardFirmware, OverloadLatchesUntilTheNextConfig) {
  Bench b;
  ConfigMsg c = b.config(2);
  c.load_cells = 2;
  c.overload = 50.0f;  // N
  c.load_cell_offset[1] = 1000;
  c.load_cell_scale[1] = 0.01f;  // N per count
  b.send(c, 0);
  b.send(b.command(1, {1000, 1000}), 10);
  b.sample.load_cell[1] = 1000 + 4999;  // 49.99 N
  b.at(1000);
  EXPECT_EQ(b.fw.outputs()[0], 1000);
  b.sample.load_cell[1] = 1000 + 5001;  // 50.01 N
  b.at(2000);
  EXPECT_EQ(b.fw.outputs()[0], 0);
  EXPECT_TRUE(b.feedback.back().status & status::kOverload);
  b.send(b.command(2, {1000, 1000}), 2500);  // still latched
  EXPECT_EQ(b.fw.outputs()[0], 0);
  b.send(c, 3000);
  b.send(b.command(1, {1000, 1000}), 3100);
  EXPECT_EQ(b.fw.outputs()[0], 1000);
}

TEST(BoardFirmware, PingGetsHeartbeatWithCounters) {
  Bench b;
  b.at(0);  // the unsolicited one at power-up
  ASSERT_EQ(b.heartbeats.size(), 1u);
  const std::uint8_t junk[] = {0x00, 0xA5, 0x5A, 0x03, 0x00, 0x11};  // garbage + a header error
  b.fw.receive(junk, sizeof junk, 10);
  b.send(PingMsg{0xABCD}, 20);
  ASSERT_EQ(b.heartbeats.size(), 2u);
  EXPECT_EQ(b.heartbeats[1].token, 0xABCDu);
  EXPECT_EQ(b.heartbeats[1].rx_header_errors, 1u);
  EXPECT_GE(b.heartbeats[1].rx_discarded_bytes, 2u);
}

}  // namespace
