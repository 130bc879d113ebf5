// "Never allocates per byte / per step", checked: the parser and the client's per-step calls run
// under a malloc/new counter (../kinematics/alloc_counter.hpp; this binary links -Wl,--wrap=malloc).

#include <gtest/gtest.h>

#include <board/frame_parser.hpp>
#include <board/protocol.hpp>

#include <random>
#include <vector>

#include "../kinematics/alloc_counter.hpp"
#include "pty_board.hpp"

namespace {

using namespace servoflow::board;
using namespace servoflow::board::test;
using Bytes = std::vector<std::uint8_t>;

TEST(FrameParser, DoesNotAllocate) {
  std::mt19937 rng(99);
  Bytes stream(20000);
  for (auto& x : stream) x = static_cast<std::uint8_t>(rng());
  Bytes f(kMaxFrameSize);
  f.resize(encode(FeedbackMsg{}, f.data(), f.size()));
  for (std::size_t i = 0; i + f.size() < stream.size(); i += 500) std::copy(f.begin(), f.end(), stream.begin() + i);
  FrameParser p;
  std::size_t frames = 0;
  servoflow_test::AllocationCounter count;
  for (std::size_t i = 0; i < stream.size(); i += 97)
    p.feed(stream.data() + i, std::min<std::size_t>(97, stream.size() - i), [&](const FrameView&) { ++frames; });
  EXPECT_EQ(count.count(), 0);
  EXPECT_GE(frames, 39u);
}

TEST(BoardClient, StepCallsDoNotAllocate) {
  Pty pty;
  Board board(pty, {2, 0, 1000000});
  BoardClient client(pty.path(), 1000000);
  client.open();
  client.begin_configure(two_channels(), 0);
  board.serve(0);
  ASSERT_TRUE(poll_until(client, 0, [&] { return client.state() == BoardClient::State::running; }));
  const std::int16_t duty[2] = {1, 2};
  for (int k = 1; k <= 20; ++k) {
    {
      servoflow_test::AllocationCounter count;
      client.poll(k * 1'000'000);
      client.send_command(duty, 2, k * 1'000'000);
      EXPECT_EQ(count.count(), 0);
    }
    board.serve(static_cast<std::uint64_t>(k) * 1000);
  }
  ASSERT_TRUE(poll_until(client, 21'000'000, [&] { return client.feedback().last_command_seq == 20; }));
}

}  // namespace
