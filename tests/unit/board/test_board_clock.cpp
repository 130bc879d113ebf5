// The board clock mapping against known offsets, delays, drift and a backlog: closed forms on a
// simulated clock, seeded delays.

#include <gtest/gtest.h>

#include <board/board_clock.hpp>

#include <random>

namespace {

using servoflow::board::BoardClock;

TEST(BoardClock, TheSmallestDelayDefinesTheOffset) {
  // Board time b (µs), true offset 5 s, delays 0.1-3 ms (seeded): the estimate lands within the
  // smallest delay of the truth, and a fresh frame's age is that small.
  BoardClock c;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> delay_us(100, 3000);
  const std::int64_t offset = 5'000'000'000;
  int min_delay = 1 << 30;
  for (std::uint64_t b = 1000; b <= 2'000'000; b += 1000) {
    const int d = delay_us(rng);
    min_delay = std::min(min_delay, d);
    c.observe(b, static_cast<std::int64_t>(b) * 1000 + offset + d * 1000);
  }
  EXPECT_GE(c.offset_ns(), offset);
  EXPECT_LE(c.offset_ns(), offset + 3'000'000);
  // The drift allowance (200 ppm) lets the estimate rise at most 200 µs/s between low bounds.
  EXPECT_LE(c.offset_ns() - offset, min_delay * 1000 + 200'000);
  // A frame sampled at b = 2.0 s, read 1 ms later: age ~1 ms.
  EXPECT_NEAR(static_cast<double>(c.age_ns(2'000'000, 2'000'000'000 + offset + 1'000'000)), 1e6, 4e5);
}

TEST(BoardClock, ABacklogOfOldFramesLooksOld) {
  // 1 kHz frames read within 0.2 ms for 1 s; then the host stops for 1 s and reads the frames the
  // board sent meanwhile all at once: each is as old as it is, although all "arrived" just now.
  BoardClock c;
  const std::int64_t offset = 123'456'789;
  for (std::uint64_t b = 1000; b <= 1'000'000; b += 1000) c.observe(b, static_cast<std::int64_t>(b) * 1000 + offset + 200'000);
  const std::int64_t now = 2'000'000'000 + offset;
  for (std::uint64_t b = 1'001'000; b <= 1'100'000; b += 1000) c.observe(b, now);  // the backlog's first 100 frames
  EXPECT_NEAR(static_cast<double>(c.age_ns(1'001'000, now)), 0.999e9, 1e6);
  EXPECT_NEAR(static_cast<double>(c.age_ns(1'100'000, now)), 0.900e9, 1e6);
  // An arrival-time rule would have called the newest of them 0 ms old.
}

TEST(BoardClock, FollowsABoardClockSlowerOrFasterThanTheHost) {
  for (double ppm : {-150.0, 0.0, 150.0}) {
    BoardClock c;  // allows 200 ppm
    const double rate = 1.0 + ppm * 1e-6;  // board µs per host µs
    std::int64_t worst = 0;
    for (std::int64_t host_us = 0; host_us <= 600'000'000; host_us += 1000) {  // 10 min at 1 kHz, 0.1 ms delay
      const std::uint64_t b = static_cast<std::uint64_t>(static_cast<double>(host_us) * rate);
      const std::int64_t host_ns = host_us * 1000 + 100'000;
      c.observe(b, host_ns);
      if (host_us > 1'000'000) worst = std::max(worst, std::abs(c.age_ns(b, host_ns)));
    }
    // A constant line delay is indistinguishable from offset: a fresh frame's age stays within a
    // few µs of 0 while the clocks drift apart by up to 90 ms.
    EXPECT_LT(worst, 5'000) << ppm << " ppm";
  }
}

}  // namespace
