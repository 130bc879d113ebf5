#pragma once
// Following-error guard: |reference - measured| of a channel above `max` for longer than `for_s`
// without a break (a drive that cannot follow: overload, a wrong gain or sign, a runaway).
//
// update(t, reference, measured, n): t in seconds (monotonic). Returns the first channel that
// tripped, or -1. No allocation after construction.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace servoflow::safety {

class FollowingErrorGuard {
 public:
  FollowingErrorGuard(int channels, double max, double for_s) : max_(max), for_s_(for_s) {
    if (channels < 1) throw std::invalid_argument("following-error guard: channels must be >= 1");
    if (!(max > 0) || !(for_s > 0)) throw std::invalid_argument("following-error guard: max and for must be > 0");
    ch_.assign(static_cast<std::size_t>(channels), Channel{});
  }

  int update(double t, const double* reference, const double* measured, int n) noexcept {
    const int m = std::min(n, static_cast<int>(ch_.size()));
    int tripped = -1;
    for (int i = 0; i < m; ++i) {
      Channel& c = ch_[static_cast<std::size_t>(i)];
      const double e = reference[i] - measured[i];
      if (!(std::abs(e) > max_)) {  // NaN never trips here: the runtime refuses NaN separately
        c.over = false;
        continue;
      }
      if (!c.over) {
        c.over = true;
        c.since = t;
        c.peak = 0;
      }
      if (std::abs(e) > std::abs(c.peak)) c.peak = e;
      c.error = e;
      c.reference = reference[i];
      c.measured = measured[i];
      if (tripped < 0 && t - c.since > for_s_) tripped = i;
    }
    return tripped;
  }
  void reset() noexcept { std::fill(ch_.begin(), ch_.end(), Channel{}); }

  double over_for(int channel, double t) const { return t - ch_[static_cast<std::size_t>(channel)].since; }
  double error(int channel) const { return ch_[static_cast<std::size_t>(channel)].error; }
  double peak(int channel) const { return ch_[static_cast<std::size_t>(channel)].peak; }
  double reference(int channel) const { return ch_[static_cast<std::size_t>(channel)].reference; }
  double measured(int channel) const { return ch_[static_cast<std::size_t>(channel)].measured; }
  double max() const { return max_; }
  double for_s() const { return for_s_; }

 private:
  struct Channel {
    bool over = false;
    double since = 0, error = 0, peak = 0, reference = 0, measured = 0;
  };
  double max_, for_s_;
  std::vector<Channel> ch_;
};

}  // namespace servoflow::safety
