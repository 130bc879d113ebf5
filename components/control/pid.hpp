#pragma once

#include <limits>
#include <optional>

namespace servoflow::control {

enum class DerivativeOn {
  kMeasurement,  // D acts on −ẏ only: a reference step gives no derivative kick
  kError,        // D acts on ṙ − ẏ (the ICaSbot paper's Eq. 18 uses the speed error)
};

enum class AntiWindup {
  kNone,            // plain integrator (for comparison; winds up under saturation)
  kClamp,           // conditional integration: stop integrating while the output is saturated
                    // and the error would drive it further into saturation
  kBackCalculation  // feed back (saturated − unsaturated) output into the integrator
};

struct PidConfig {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
  double output_min = -std::numeric_limits<double>::infinity();
  double output_max = std::numeric_limits<double>::infinity();
  // Limits on the integral term itself (in output units), independent of the output limits.
  std::optional<double> integral_min;
  std::optional<double> integral_max;
  DerivativeOn derivative_on = DerivativeOn::kMeasurement;
  // First-order low-pass on the derivative term [Hz]; 0 = unfiltered. Discretised exactly for a
  // sample-and-hold input: alpha = 1 − exp(−2π f dt).
  double derivative_filter_hz = 0.0;
  AntiWindup anti_windup = AntiWindup::kClamp;
  // Back-calculation tracking gain [1/s] (1/Tt); used only with kBackCalculation. With
  // gain·dt = 1 the integrator is reset exactly to the value that just saturates the output.
  double back_calculation_gain = 1.0;
};

struct PidInput {
  double reference = 0.0;
  double measured = 0.0;
  // When present, the derivative uses these rates directly instead of differencing the signal
  // (a rate missing here is still differenced). Eq. 18 of the ICaSbot paper puts the speed
  // error on D: pass the desired and the measured drum speed.
  std::optional<double> reference_rate;
  std::optional<double> measured_rate;
  double feedforward = 0.0;  // added to P + I + D before saturation
};

struct PidOutput {
  double output = 0.0;  // saturated command, 0 on a fault
  double p = 0.0;
  double i = 0.0;
  double d = 0.0;
  bool saturated = false;  // the unsaturated command was outside [output_min, output_max]
  bool fault = false;      // a non-finite input or dt <= 0: output forced to 0 (see Pid)
};

// Discrete PID with feedforward, output and integral limits, anti-windup, an optional filtered
// derivative and no derivative kick on the first step (a signal's first sample has no
// predecessor, so its difference is taken as 0).
// step(input, dt): units are the caller's (e.g. rad in, V or PWM fraction out; dt in s). The
// integral term is stored in output units, so changing ki between runs does not bump the output.
// Construction throws std::invalid_argument on bad gains or limits. step() never allocates or
// throws; a NaN/Inf input or a non-positive dt returns output 0 with fault = true and keeps the
// integral as it was, so NaN never reaches the integrator; the next good step restarts the
// derivative as on a first step, because the time since the last good sample is unknown.
class Pid {
 public:
  using Config = PidConfig;
  using Input = PidInput;
  using Output = PidOutput;

  explicit Pid(const PidConfig& config);

  PidOutput step(const PidInput& input, double dt) noexcept;
  void reset() noexcept;

  // Preloads the integral term (output units), e.g. for bumpless transfer from manual control.
  void set_integral(double value) noexcept;
  double integral() const noexcept { return integral_; }
  const PidConfig& config() const noexcept { return config_; }

 private:
  double clamp_integral(double value) const noexcept;

  PidConfig config_;
  double integral_ = 0.0;
  double d_filtered_ = 0.0;
  double prev_reference_ = 0.0;
  double prev_measured_ = 0.0;
  bool has_previous_ = false;
};

}  // namespace servoflow::control
