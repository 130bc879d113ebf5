#pragma once
// Maps the board's clock (FEEDBACK time, µs since its power-up) onto the host's monotonic clock,
// so the host judges a frame's age by when the board sampled it, not by when the host got round
// to reading it. A backlog of old frames drained from the serial line after the host was stopped
// (SIGSTOP, a VM pause, a starved machine) then looks as old as it is.
//
// offset = host time - board time. Each frame gives an upper bound on it (the frame cannot have
// been read before it was sampled): host_read - board_time = offset + delay, delay >= 0. The
// estimate is the smallest such bound seen, allowed to rise at `max_drift` (s/s) between frames
// so that a board crystal running slower than the host's is followed; a faster one lowers the
// bounds by itself. The mapped time is therefore never later than the true sampling time plus
// the smallest delay observed, so ages are never underestimated by more than that. Constant
// line latency is indistinguishable from offset and counts as zero age. No allocation, no throw.

#include <cstdint>

namespace servoflow::board {

class BoardClock {
 public:
  explicit BoardClock(double max_drift = 200e-6) : max_drift_(max_drift) {}

  void reset() noexcept { valid_ = false; }
  // A frame stamped board_us on the board was read at host_ns.
  void observe(std::uint64_t board_us, std::int64_t host_ns) noexcept {
    const std::int64_t bound = host_ns - static_cast<std::int64_t>(board_us) * 1000;
    if (!valid_) {
      offset_ns_ = bound;
      at_ns_ = host_ns;
      valid_ = true;
      return;
    }
    const std::int64_t elapsed = host_ns > at_ns_ ? host_ns - at_ns_ : 0;
    const std::int64_t aged = offset_ns_ + static_cast<std::int64_t>(max_drift_ * static_cast<double>(elapsed));
    offset_ns_ = bound < aged ? bound : aged;
    if (host_ns > at_ns_) at_ns_ = host_ns;
  }
  bool valid() const noexcept { return valid_; }
  // Host time (ns) at which the board's clock showed board_us.
  std::int64_t host_time(std::uint64_t board_us) const noexcept {
    return static_cast<std::int64_t>(board_us) * 1000 + offset_ns_;
  }
  // How long ago, at host time now_ns, the board sampled a frame stamped board_us.
  std::int64_t age_ns(std::uint64_t board_us, std::int64_t now_ns) const noexcept { return now_ns - host_time(board_us); }
  std::int64_t offset_ns() const noexcept { return offset_ns_; }

 private:
  double max_drift_;
  bool valid_ = false;
  std::int64_t offset_ns_ = 0;
  std::int64_t at_ns_ = 0;
};

}  // namespace servoflow::board
