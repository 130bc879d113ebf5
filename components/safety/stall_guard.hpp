#pragma once
// Stall guard: a channel driven with at least `min_command` whose shaft has not moved by
// `min_motion` within `for_s` of being commanded (a jammed motor, an unplugged motor or encoder,
// a broken coupling). Motion restarts the clock; a command below min_command disarms it.
//
// update(t, command, position, n): t in seconds (monotonic), command and position per channel.
// Returns the first channel that tripped, or -1. No allocation after construction.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace servoflow::safety {

class StallGuard {
 public:
  StallGuard(int channels, double min_command, double min_motion, double for_s)
      : min_command_(min_command), min_motion_(min_motion), for_s_(for_s) {
    if (channels < 1) throw std::invalid_argument("stall guard: channels must be >= 1");
    if (!(min_command > 0) || !(min_motion > 0) || !(for_s > 0))
      throw std::invalid_argument("stall guard: min_command, min_motion and for must be > 0");
    ch_.assign(static_cast<std::size_t>(channels), Channel{});
  }

  int update(double t, const double* command, const double* position, int n) noexcept {
    const int m = std::min(n, static_cast<int>(ch_.size()));
    int tripped = -1;
    for (int i = 0; i < m; ++i) {
      Channel& c = ch_[static_cast<std::size_t>(i)];
      const double u = command[i];
      if (!(std::abs(u) >= min_command_) || !std::isfinite(position[i])) {
        c.armed = false;
        continue;
      }
      if (!c.armed || std::abs(position[i] - c.start_position) >= min_motion_) {
        c.armed = true;  // (re)start the window here
        c.start_t = t;
        c.start_position = position[i];
        c.min_abs_command = c.max_abs_command = std::abs(u);
        c.last_command = u;
        c.moved = 0;
        continue;
      }
      c.min_abs_command = std::min(c.min_abs_command, std::abs(u));
      c.max_abs_command = std::max(c.max_abs_command, std::abs(u));
      c.last_command = u;
      c.moved = std::abs(position[i] - c.start_position);
      if (tripped < 0 && t - c.start_t >= for_s_) tripped = i;
    }
    return tripped;
  }
  void reset() noexcept { std::fill(ch_.begin(), ch_.end(), Channel{}); }

  // For the fault message, after update() returned `channel`.
  double commanded_for(int channel, double t) const { return t - ch_[static_cast<std::size_t>(channel)].start_t; }
  double moved(int channel) const { return ch_[static_cast<std::size_t>(channel)].moved; }
  double min_abs_command(int channel) const { return ch_[static_cast<std::size_t>(channel)].min_abs_command; }
  double max_abs_command(int channel) const { return ch_[static_cast<std::size_t>(channel)].max_abs_command; }
  double last_command(int channel) const { return ch_[static_cast<std::size_t>(channel)].last_command; }
  double min_command() const { return min_command_; }
  double min_motion() const { return min_motion_; }
  double for_s() const { return for_s_; }

 private:
  struct Channel {
    bool armed = false;
    double start_t = 0, start_position = 0, moved = 0;
    double min_abs_command = 0, max_abs_command = 0, last_command = 0;
  };
  double min_command_, min_motion_, for_s_;
  std::vector<Channel> ch_;
};

}  // namespace servoflow::safety
