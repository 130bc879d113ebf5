#include <sources/multi_sine.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <sources/cycles.hpp>

namespace servoflow::sources {

MultiSine::MultiSine(const MultiSineConfig& config) : config_(config) {
  const std::size_t n = config.frequencies_hz.size();
  if (n == 0) throw std::invalid_argument("MultiSine: frequencies_hz is empty");
  if (config.amplitudes.size() != n) {
    throw std::invalid_argument("MultiSine: " + std::to_string(config.amplitudes.size()) +
                                " amplitudes for " + std::to_string(n) + " frequencies");
  }
  if (config.phases.empty()) config_.phases.assign(n, 0.0);
  if (config_.phases.size() != n) {
    throw std::invalid_argument("MultiSine: " + std::to_string(config.phases.size()) +
                                " phases for " + std::to_string(n) + " frequencies (or none)");
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(config.frequencies_hz[k]) || config.frequencies_hz[k] < 0.0) {
      throw std::invalid_argument("MultiSine: frequencies_hz[" + std::to_string(k) +
                                  "] must be finite and >= 0 (got " +
                                  std::to_string(config.frequencies_hz[k]) + ")");
    }
    if (!std::isfinite(config.amplitudes[k]) || !std::isfinite(config_.phases[k])) {
      throw std::invalid_argument("MultiSine: amplitude and phase " + std::to_string(k) +
                                  " must be finite");
    }
  }
  if (!std::isfinite(config.offset)) {
    throw std::invalid_argument("MultiSine: offset must be finite");
  }
}

double MultiSine::value(double t) const noexcept {
  double sum = 0.0;
  for (std::size_t k = 0; k < config_.frequencies_hz.size(); ++k) {
    sum += config_.amplitudes[k] * sin_of_cycles(config_.frequencies_hz[k] * t, config_.phases[k]);
  }
  return config_.offset + sum;
}

double MultiSine::peak(double period, int samples) const {
  if (!(period > 0.0) || samples < 1) {
    throw std::invalid_argument("MultiSine::peak: period must be > 0 and samples >= 1");
  }
  double peak = 0.0;
  for (int i = 0; i < samples; ++i) {
    peak = std::max(peak, std::abs(value(period * i / samples) - config_.offset));
  }
  return peak;
}

double MultiSine::rms() const noexcept {
  double power = 0.0;
  for (double a : config_.amplitudes) power += 0.5 * a * a;
  return std::sqrt(power);
}

std::vector<double> schroeder_phases(const std::vector<double>& amplitudes) {
  double total = 0.0;
  for (double a : amplitudes) total += a * a;
  if (amplitudes.empty() || !(total > 0.0) || !std::isfinite(total)) {
    throw std::invalid_argument("schroeder_phases: needs at least one non-zero, finite amplitude");
  }
  // φ_k in cycles: −Σ_{l<k} (k − l) p_l, accumulated as running sums so it is O(n).
  std::vector<double> phases(amplitudes.size());
  double cycles = 0.0;
  double power_so_far = 0.0;  // Σ_{l<k} p_l
  for (std::size_t k = 0; k < amplitudes.size(); ++k) {
    cycles -= power_so_far;  // φ_{k+1} − φ_k = −Σ_{l<=k} p_l
    cycles -= std::floor(cycles);
    phases[k] = kTwoPi * cycles;
    power_so_far += amplitudes[k] * amplitudes[k] / total;
  }
  return phases;
}

}  // namespace servoflow::sources
