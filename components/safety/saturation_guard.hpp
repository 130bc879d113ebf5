#pragma once
// Saturation guard: a channel whose output sat at its limit for most of a recent window. A loop
// that limit-cycles at +-100 % crosses zero every half period, so "saturated without a break for
// T" would never trip on it; the guard counts saturated steps in a sliding window instead.
//
// update(values, n) once per driver step: channel i counts as saturated when |values[i]| >= level.
// It trips when, over the last `window_steps` steps (all of them seen), at least `fraction` of
// them were saturated. Construction allocates the window; update() does not allocate or throw.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace servoflow::safety {

class SaturationGuard {
 public:
  SaturationGuard(int channels, double level, int window_steps, double fraction)
      : channels_(channels), level_(level), window_(window_steps), fraction_(fraction) {
    if (channels < 1) throw std::invalid_argument("saturation guard: channels must be >= 1");
    if (!(level > 0) || !std::isfinite(level)) throw std::invalid_argument("saturation guard: level must be > 0");
    if (window_steps < 1) throw std::invalid_argument("saturation guard: the window must hold at least one step");
    if (!(fraction > 0 && fraction <= 1)) throw std::invalid_argument("saturation guard: fraction must be in (0, 1]");
    flags_.assign(static_cast<std::size_t>(channels) * static_cast<std::size_t>(window_steps), 0);
    count_.assign(static_cast<std::size_t>(channels), 0);
    last_.assign(static_cast<std::size_t>(channels), 0.0);
    needed_ = static_cast<int>(std::ceil(fraction * window_steps - 1e-9));
  }

  // Returns the first channel that tripped at this step, or -1.
  int update(const double* values, int n) noexcept {
    const int m = std::min(n, channels_);
    int tripped = -1;
    for (int i = 0; i < m; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      std::uint8_t& slot = flags_[k * static_cast<std::size_t>(window_) + static_cast<std::size_t>(head_)];
      const std::uint8_t now = std::abs(values[i]) >= level_ ? 1 : 0;  // NaN: not saturated
      count_[k] += now - slot;
      slot = now;
      last_[k] = values[i];
      if (tripped < 0 && seen_ + 1 >= window_ && count_[k] >= needed_) tripped = i;
    }
    head_ = (head_ + 1) % window_;
    if (seen_ < window_) ++seen_;
    return tripped;
  }
  void reset() noexcept {
    std::fill(flags_.begin(), flags_.end(), 0);
    std::fill(count_.begin(), count_.end(), 0);
    head_ = seen_ = 0;
  }

  int saturated_steps(int channel) const { return count_[static_cast<std::size_t>(channel)]; }
  int window_steps() const { return window_; }
  double last(int channel) const { return last_[static_cast<std::size_t>(channel)]; }
  double level() const { return level_; }
  double fraction() const { return fraction_; }

 private:
  int channels_;
  double level_;
  int window_;
  double fraction_;
  int needed_ = 1;
  int head_ = 0, seen_ = 0;
  std::vector<std::uint8_t> flags_;  // channel-major ring of the last window_ steps
  std::vector<int> count_;
  std::vector<double> last_;
};

}  // namespace servoflow::safety
