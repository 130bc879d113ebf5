// The host client against the reference firmware over a real pseudo-terminal, single-threaded:
// every wait is a poll() on the pty for the bytes just written (bounded), never a sleep.

#include <gtest/gtest.h>

#include <poll.h>
#include <unistd.h>

#include <string>

#include "pty_board.hpp"

namespace {

using namespace servoflow::board;
using namespace servoflow::board::test;

TEST(BoardClient, HandshakeCommandAndFeedbackOverAPty) {
  Pty pty;
  Board board(pty, {2, 0, 1000000});
  BoardClient client(pty.path(), 1000000);
  client.open();
  client.begin_configure(two_channels(), 0);
  EXPECT_EQ(client.state(), BoardClient::State::configuring);
  board.serve(0);
  ASSERT_TRUE(poll_until(client, 0, [&] { return client.state() == BoardClient::State::running; }));
  EXPECT_EQ(client.ack().board_channels, 2);
  EXPECT_EQ(client.ack().config_id, client.config().config_id);

  const std::int16_t duty[2] = {1500, -700};
  ASSERT_TRUE(client.send_command(duty, 2, 500000));
  EXPECT_EQ(client.last_command_seq(), 1u);
  board.sample.encoder[0] = 1234;
  board.serve(1000);  // the command arrives, then the 1 ms FEEDBACK is due
  EXPECT_EQ(board.fw.outputs()[0], 1500);
  EXPECT_EQ(board.fw.outputs()[1], -700);
  ASSERT_TRUE(poll_until(client, 1'000'000, [&] { return client.has_feedback(); }));
  EXPECT_EQ(client.feedback().last_command_seq, 1u);
  EXPECT_EQ(client.feedback().encoder[0], 1234);
  EXPECT_EQ(client.feedback().applied[1], -700);
  EXPECT_EQ(client.feedback_ns(), 1'000'000);
  EXPECT_EQ(client.stats().feedback_lost, 0u);
}

TEST(BoardClient, IgnoresFeedbackOfAnEarlierConfiguration) {
  Pty pty;
  Board board(pty, {2, 0, 1000000});
  BoardClient client(pty.path(), 1000000);
  client.open();
  client.begin_configure(two_channels(), 0);
  board.serve(0);
  ASSERT_TRUE(poll_until(client, 0, [&] { return client.state() == BoardClient::State::running; }));
  // Reconfigure: the board keeps streaming under the old configuration until it reads the new
  // CONFIG; such FEEDBACK must not be taken as current.
  ConfigMsg c = two_channels();
  c.channels = 1;
  client.begin_configure(c, 5'000'000);
  board.fw.send_feedback(board.sample, 4000);  // an old-configuration frame already on the line
  board.serve(5000);
  ASSERT_TRUE(poll_until(client, 5'000'000, [&] { return client.state() == BoardClient::State::running; }));
  EXPECT_FALSE(client.has_feedback());
  EXPECT_GE(client.stats().ignored, 1u);
}

TEST(BoardClient, ConfigRefusedByTheBoard) {
  Pty pty;
  Board board(pty, {1, 0, 1000000});
  BoardClient client(pty.path(), 1000000);
  client.open();
  client.begin_configure(two_channels(), 0);
  board.serve(0);
  ASSERT_TRUE(poll_until(client, 0, [&] { return client.state() == BoardClient::State::refused; }));
  EXPECT_STREQ(client.last_error().text.data(), "channels 2: board has 1..1");
}

TEST(BoardClient, ResendsConfigUntilAnswered) {
  Pty pty;
  Board board(pty, {2, 0, 1000000});
  BoardClient client(pty.path(), 1000000);
  client.open();
  client.begin_configure(two_channels(), 0);
  // The first CONFIG is lost on the way (read and thrown away).
  pollfd p{pty.fd(), POLLIN, 0};
  ::poll(&p, 1, 1000);
  std::uint8_t junk[256];
  while (::read(pty.fd(), junk, sizeof junk) > 0) {
  }
  client.poll(50'000'000);  // 50 ms: too early to resend
  EXPECT_EQ(client.stats().configs_sent, 1u);
  client.poll(100'000'000);
  EXPECT_EQ(client.stats().configs_sent, 2u);
  board.serve(100000);
  ASSERT_TRUE(poll_until(client, 100'000'000, [&] { return client.state() == BoardClient::State::running; }));
}

// A version-1 board (simulated by hand on the pty) refuses the version-2 CONFIG: the client asks
// again in version 1 and runs with a version-1 ACK (no encoder resolutions).
TEST(BoardClient, FallsBackToProtocol1ForAnOlderBoard) {
  Pty pty;
  BoardClient client(pty.path(), 1000000);
  client.open();
  client.begin_configure(two_channels(), 0);
  auto read_config = [&](ConfigMsg& c) {
    pollfd p{pty.fd(), POLLIN, 0};
    ::poll(&p, 1, 1000);
    std::uint8_t buf[256];
    const ssize_t n = ::read(pty.fd(), buf, sizeof buf);
    FrameParser parser;
    bool got = false;
    parser.feed(buf, n > 0 ? static_cast<std::size_t>(n) : 0, [&](const FrameView& f) { got = decode(f, c) == DecodeStatus::ok; });
    return got;
  };
  auto answer = [&](const auto& msg) {
    std::uint8_t frame[kMaxFrameSize];
    const std::size_t n = encode(msg, frame, sizeof frame);
    ASSERT_EQ(::write(pty.fd(), frame, n), static_cast<ssize_t>(n));
  };
  ConfigMsg c;
  ASSERT_TRUE(read_config(c));
  EXPECT_EQ(c.version, 2);
  answer(make_error(ErrorCode::bad_version, static_cast<std::uint8_t>(MsgType::config), 2, "protocol version 2, board speaks 1"));
  ASSERT_TRUE(poll_until(client, 0, [&] { return client.stats().version_fallbacks == 1; }));
  EXPECT_EQ(client.state(), BoardClient::State::configuring);
  ASSERT_TRUE(read_config(c));
  EXPECT_EQ(c.version, 1);
  ConfigAckMsg ack;
  ack.version = 1;
  ack.board_channels = 2;
  ack.config_id = c.config_id;
  ack.feedback_hz = 1000;
  ack.watchdog_ms = 50;
  answer(ack);
  ASSERT_TRUE(poll_until(client, 0, [&] { return client.state() == BoardClient::State::running; }));
  EXPECT_EQ(client.ack().version, 1);
}

TEST(BoardClient, HangupIsReportedAsDisconnected) {
  Pty pty;
  Board board(pty, {2, 0, 1000000});
  BoardClient client(pty.path(), 1000000);
  client.open();
  client.begin_configure(two_channels(), 0);
  board.serve(0);
  ASSERT_TRUE(poll_until(client, 0, [&] { return client.state() == BoardClient::State::running; }));
  pty.close();  // the board goes away
  ASSERT_TRUE(poll_until(client, 0, [&] { return client.state() == BoardClient::State::disconnected; }));
  EXPECT_NE(std::string(client.io_error()).find("read"), std::string::npos) << client.io_error();
  const std::int16_t duty[2] = {0, 0};
  EXPECT_FALSE(client.send_command(duty, 2, 0));
}

TEST(BoardClient, OpenFailsWithTheDeviceAndReason) {
  BoardClient missing("/dev/servoflow-no-such-board", 1000000);
  try {
    missing.open();
    FAIL() << "opened a missing device";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/servoflow-no-such-board: cannot open: No such file"), std::string::npos)
        << e.what();
  }
  Pty pty;
  BoardClient bad_baud(pty.path(), 123456);
  try {
    bad_baud.open();
    FAIL() << "accepted 123456 baud";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("baud rate 123456 is not supported; valid: 9600"), std::string::npos) << e.what();
  }
  BoardClient first(pty.path(), 1000000), second(pty.path(), 1000000);
  first.open();
  try {
    second.open();
    FAIL() << "two clients on one device";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another process"), std::string::npos) << e.what();
  }
}

TEST(BoardClient, ConfigureTimesOutWithWhatItHeard) {
  Pty pty;  // nobody answers
  BoardClient client(pty.path(), 1000000);
  client.open();
  try {
    client.configure(two_channels(), 0.05);
    FAIL() << "configured without a board";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no CONFIG_ACK within 0.05 s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nothing received"), std::string::npos) << e.what();
  }
}

}  // namespace
