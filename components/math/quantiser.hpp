#pragma once

namespace servoflow::math {

enum class Rounding {
  kNearestTiesAway,  // round half away from zero (std::round): 2.5 q → 3 q, −2.5 q → −3 q
  kNearestTiesEven,  // round half to even (IEEE 754's default): 2.5 q → 2 q, 3.5 q → 4 q
  kFloor,            // toward −inf: an incremental encoder's count
  kTowardZero,       // truncation
};

struct QuantiserConfig {
  double interval = 1.0;  // q [unit], > 0
  double offset = 0.0;    // o [unit]: the levels are o + n·q
  Rounding rounding = Rounding::kNearestTiesAway;
};

// Uniform quantiser: y = o + q·R((x − o)/q) with R the configured rounding of the quotient (the
// quotient is one correctly rounded division, so "ties" are ties of that double). The rounding
// never depends on the floating-point environment. Quotients beyond 2⁵³ are already integers
// and pass unchanged; NaN stays NaN. The constructor throws std::invalid_argument on a
// non-positive or non-finite interval or a non-finite offset; quantise() never allocates or
// throws. level() gives the integer n of the level (as a double).
class Quantiser {
 public:
  explicit Quantiser(const QuantiserConfig& config);

  double quantise(double x) const noexcept { return config_.offset + config_.interval * level(x); }
  double level(double x) const noexcept;
  const QuantiserConfig& config() const noexcept { return config_; }

 private:
  QuantiserConfig config_;
};

}  // namespace servoflow::math
