#pragma once

#include <cstdint>

namespace servoflow::estimation {

struct EncoderConfig {
  std::int64_t counts_per_rev = 0;  // > 0 unless exact (quadrature edges, i.e. 4 × lines)
  bool exact = false;               // no quantisation: measure() returns the angle unchanged
};

// Incremental encoder model. quantise() gives the count a real encoder would show for a shaft
// angle: the largest n with n·2π/cpr <= angle (floor, so negative angles read −1 just below 0),
// and counts_to_angle(quantise(a)) <= a < counts_to_angle(quantise(a) + 1) holds exactly in
// floating point, and whole revolutions are exact (quantise(2π·m) = m·cpr). Angles in rad. Construction throws std::invalid_argument on counts_per_rev <= 0
// (unless exact); the rest never allocates or throws. A NaN angle quantises to 0; angles beyond
// ±2^62 counts saturate.
class Encoder {
 public:
  explicit Encoder(const EncoderConfig& config);

  std::int64_t quantise(double angle) const noexcept;
  double counts_to_angle(std::int64_t counts) const noexcept;
  // What a sensor reports: the quantised angle, or the angle itself in exact mode.
  double measure(double angle) const noexcept;
  // One count [rad]: 2π/cpr (0 in exact mode without counts_per_rev).
  double resolution() const noexcept { return resolution_; }
  const EncoderConfig& config() const noexcept { return config_; }

 private:
  EncoderConfig config_;
  double resolution_ = 0.0;
};

struct EncoderEstimatorConfig {
  EncoderConfig encoder;
  // First-order low-pass on the finite-difference velocity [Hz]; 0 = none. Discretised exactly
  // for a held input: alpha = 1 − exp(−2π f dt).
  double velocity_filter_hz = 0.0;
  bool estimate_acceleration = false;
  // Low-pass on the second-difference acceleration [Hz]; 0 = none.
  double acceleration_filter_hz = 0.0;
};

struct EncoderEstimate {
  double position = 0.0;      // [rad], unfiltered (the quantised angle)
  double velocity = 0.0;      // [rad/s]
  double acceleration = 0.0;  // [rad/s²], 0 unless estimate_acceleration
  bool velocity_valid = false;      // at least one difference taken since construction/reset
  bool acceleration_valid = false;  // at least one second difference taken
  bool fault = false;               // NaN angle (sample rejected) or bad dt (differences restart)
};

// Position, velocity and acceleration from encoder readings. Velocity is the backward
// difference over the elapsed time, then low-passed; acceleration is the second difference of
// the positions (the three-point formula for unequal steps), then low-passed. Each filter
// starts at its first raw value, so a ramp's velocity is exact from the second sample on.
// Because the filter uses the current difference, its half-sample lead cancels the difference's
// half-sample delay: velocity behaves like the continuous filter 1/(1 + s/2πf) applied to the true
// velocity and sampled (a velocity step gives v·(1 − exp(−2πf t)) exactly at the samples).
// update(angle, dt): angle [rad] as measured, dt [s] since the previous call; update_counts()
// converts counts first. dt of the very first sample is not used. On the first sample velocity
// and acceleration are 0.
// A NaN angle is rejected (fault, the last estimate is repeated) and its dt is carried into the
// next difference, so a dropped sample does not bias the velocity. A non-positive or non-finite
// dt also faults: the angle is taken as a new first sample (the elapsed time is unknown) and the
// last velocity and acceleration are held until new differences exist; the filters continue
// from them. Construction throws std::invalid_argument on a bad config; update() never
// allocates or throws.
class EncoderEstimator {
 public:
  explicit EncoderEstimator(const EncoderEstimatorConfig& config);

  EncoderEstimate update(double angle, double dt) noexcept;
  EncoderEstimate update_counts(std::int64_t counts, double dt) noexcept;
  void reset() noexcept;

  const Encoder& encoder() const noexcept { return encoder_; }
  const EncoderEstimatorConfig& config() const noexcept { return config_; }

 private:
  EncoderEstimatorConfig config_;
  Encoder encoder_;
  EncoderEstimate last_;
  double prev_angle_ = 0.0;
  double prev_raw_velocity_ = 0.0;
  double prev_dt_ = 0.0;
  double pending_dt_ = 0.0;  // time carried over rejected samples
  int history_ = 0;  // samples in the current difference chain: 0, 1, or 2 (= enough for accel)
};

}  // namespace servoflow::estimation
