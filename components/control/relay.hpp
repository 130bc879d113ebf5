#pragma once

#include <cmath>

namespace servoflow::control {

// A relay with hysteresis for the relay (Astrom-Hagglund) experiment: the output is
// bias + amplitude while the error is above +hysteresis, bias - amplitude once it falls below
// -hysteresis, and keeps its last side in between (the band keeps encoder quantisation from making
// it chatter). The first step takes the side of the error's sign (+ for 0). Header-only; step()
// does not allocate or throw; a non-finite error keeps the side and returns the bias.
class Relay {
 public:
  Relay(double amplitude, double hysteresis) : amplitude_(amplitude), hysteresis_(hysteresis) {}

  double step(double error, double bias = 0.0) noexcept {
    if (!std::isfinite(error)) return bias;
    if (side_ == 0) side_ = error >= 0.0 ? 1 : -1;
    else if (error > hysteresis_) side_ = 1;
    else if (error < -hysteresis_) side_ = -1;
    return bias + side_ * amplitude_;
  }
  void reset() noexcept { side_ = 0; }
  int side() const noexcept { return side_; }
  double amplitude() const noexcept { return amplitude_; }
  double hysteresis() const noexcept { return hysteresis_; }

 private:
  double amplitude_;
  double hysteresis_;
  int side_ = 0;
};

}  // namespace servoflow::control
