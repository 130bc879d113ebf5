#include <filters/analog_filter.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::filters {
namespace {

constexpr double kPi = 3.14159265358979323846;

double omega(double hz, const char* who, const char* name) {
  if (!std::isfinite(hz) || hz <= 0.0) {
    throw std::invalid_argument(std::string(who) + ": " + name +
                                " must be finite and > 0 Hz (got " + std::to_string(hz) + ")");
  }
  return 2.0 * kPi * hz;
}

void require_order(int order, const char* who) {
  if (order < 1 || order > 16) {
    throw std::invalid_argument(std::string(who) + ": order must be 1..16 (got " +
                                std::to_string(order) + ")");
  }
}

// ζ_k = sin(π (2k − 1) / (2N)) for the ⌊N/2⌋ complex pole pairs.
double butterworth_damping(int k, int order) {
  return std::sin(kPi * (2.0 * k - 1.0) / (2.0 * order));
}

}  // namespace

std::complex<double> analog_response(const AnalogFilter& filter, std::complex<double> s) {
  std::complex<double> h = 1.0;
  for (const AnalogSection& q : filter.sections) {
    h *= ((q.b2 * s + q.b1) * s + q.b0) / ((q.a2 * s + q.a1) * s + q.a0);
  }
  return h;
}

std::complex<double> analog_frequency_response(const AnalogFilter& filter, double frequency_hz) {
  return analog_response(filter, {0.0, 2.0 * kPi * frequency_hz});
}

AnalogFilter first_order_low_pass(double cutoff_hz) {
  const double w = omega(cutoff_hz, "first_order_low_pass", "cutoff_hz");
  return {{AnalogSection{0.0, 0.0, w, 0.0, 1.0, w}}};
}

AnalogFilter first_order_high_pass(double cutoff_hz) {
  const double w = omega(cutoff_hz, "first_order_high_pass", "cutoff_hz");
  return {{AnalogSection{0.0, 1.0, 0.0, 0.0, 1.0, w}}};
}

AnalogFilter second_order_low_pass(double natural_hz, double damping) {
  const double w = omega(natural_hz, "second_order_low_pass", "natural_hz");
  if (!std::isfinite(damping) || damping <= 0.0) {
    throw std::invalid_argument("second_order_low_pass: damping must be finite and > 0 (got " +
                                std::to_string(damping) + ")");
  }
  return {{AnalogSection{0.0, 0.0, w * w, 1.0, 2.0 * damping * w, w * w}}};
}

AnalogFilter second_order_high_pass(double natural_hz, double damping) {
  const double w = omega(natural_hz, "second_order_high_pass", "natural_hz");
  if (!std::isfinite(damping) || damping <= 0.0) {
    throw std::invalid_argument("second_order_high_pass: damping must be finite and > 0 (got " +
                                std::to_string(damping) + ")");
  }
  return {{AnalogSection{1.0, 0.0, 0.0, 1.0, 2.0 * damping * w, w * w}}};
}

AnalogFilter notch(double centre_hz, double quality, double depth) {
  const double w = omega(centre_hz, "notch", "centre_hz");
  if (!std::isfinite(quality) || quality <= 0.0) {
    throw std::invalid_argument("notch: quality must be finite and > 0 (got " +
                                std::to_string(quality) + ")");
  }
  if (!(depth >= 0.0 && depth < 1.0)) {
    throw std::invalid_argument("notch: depth (the gain at the centre) must be in [0, 1) (got " +
                                std::to_string(depth) + ")");
  }
  const double zeta = 0.5 / quality;
  return {{AnalogSection{1.0, 2.0 * depth * zeta * w, w * w, 1.0, 2.0 * zeta * w, w * w}}};
}

AnalogFilter butterworth_low_pass(int order, double cutoff_hz) {
  require_order(order, "butterworth_low_pass");
  const double w = omega(cutoff_hz, "butterworth_low_pass", "cutoff_hz");
  AnalogFilter f;
  for (int k = 1; k <= order / 2; ++k) {
    f.sections.push_back({0.0, 0.0, w * w, 1.0, 2.0 * butterworth_damping(k, order) * w, w * w});
  }
  if (order % 2 == 1) f.sections.push_back({0.0, 0.0, w, 0.0, 1.0, w});
  return f;
}

AnalogFilter butterworth_high_pass(int order, double cutoff_hz) {
  require_order(order, "butterworth_high_pass");
  const double w = omega(cutoff_hz, "butterworth_high_pass", "cutoff_hz");
  AnalogFilter f;
  for (int k = 1; k <= order / 2; ++k) {
    f.sections.push_back({1.0, 0.0, 0.0, 1.0, 2.0 * butterworth_damping(k, order) * w, w * w});
  }
  if (order % 2 == 1) f.sections.push_back({0.0, 1.0, 0.0, 0.0, 1.0, w});
  return f;
}

AnalogFilter lead_lag(double gain, double zero_hz, double pole_hz) {
  const double wz = omega(zero_hz, "lead_lag", "zero_hz");
  const double wp = omega(pole_hz, "lead_lag", "pole_hz");
  if (!std::isfinite(gain) || gain == 0.0) {
    throw std::invalid_argument("lead_lag: gain must be finite and non-zero (got " +
                                std::to_string(gain) + ")");
  }
  return {{AnalogSection{0.0, gain / wz, gain, 0.0, 1.0 / wp, 1.0}}};
}

}  // namespace servoflow::filters
