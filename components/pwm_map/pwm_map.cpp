#include <pwm_map/pwm_map.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace servoflow::pwm_map {

PwmMapConfig icasbot_pwm_map_config() {
  PwmMapConfig c;
  c.transient.assign(kIcasbotTable2.begin(), kIcasbotTable2.end());
  c.steady_state.assign(kIcasbotTable3.begin(), kIcasbotTable3.end());
  return c;
}

namespace {
bool finite(const PwmPolynomial& p) {
  return std::isfinite(p.d) && std::isfinite(p.e) && std::isfinite(p.f) && std::isfinite(p.a) && std::isfinite(p.b);
}
}  // namespace

PwmMap::PwmMap(PwmMapConfig config) : config_(std::move(config)) {
  if (config_.steady_state.empty()) throw std::invalid_argument("PwmMap: no motors in steady_state table");
  if (config_.transient.size() != config_.steady_state.size())
    throw std::invalid_argument("PwmMap: transient table has " + std::to_string(config_.transient.size()) +
                                " motors, steady_state " + std::to_string(config_.steady_state.size()));
  if (!(config_.max_speed_rpm > 0.0)) throw std::invalid_argument("PwmMap: max_speed_rpm must be > 0");
  if (!(config_.max_torque >= config_.min_torque)) throw std::invalid_argument("PwmMap: max_torque < min_torque");
  for (std::size_t i = 0; i < config_.steady_state.size(); ++i)
    for (const auto* t : {&config_.transient[i], &config_.steady_state[i]})
      if (!finite(t->up) || !finite(t->down))
        throw std::invalid_argument("PwmMap: non-finite coefficient for motor " + std::to_string(i + 1));
}

const PwmPolynomial& PwmMap::equation(std::size_t motor, Direction dir, PwmRegime regime) const {
  const auto& table = regime == PwmRegime::kTransient ? config_.transient : config_.steady_state;
  return table.at(motor)[dir];
}

PwmCommand PwmMap::evaluate(std::size_t motor, double beta_dot, double torque, PwmRegime regime) const {
  PwmCommand out;
  if (motor >= motor_count() || !std::isfinite(beta_dot) || !std::isfinite(torque)) {
    out.valid = false;
    return out;
  }
  const auto& table = regime == PwmRegime::kTransient ? config_.transient : config_.steady_state;
  out.direction = beta_dot >= 0.0 ? Direction::kUp : Direction::kDown;
  double n = std::abs(beta_dot) * kRadPerSecToRpm;
  if (n > config_.max_speed_rpm) {
    n = config_.max_speed_rpm;
    out.speed_clamped = true;
  }
  out.speed_rpm = n;
  out.torque_outside_fit = torque < config_.min_torque || torque > config_.max_torque;
  out.unclamped_percent = table[motor][out.direction](n, torque);
  out.percent = std::clamp(out.unclamped_percent, 0.0, 100.0);
  out.pwm_clamped = out.percent != out.unclamped_percent;
  out.fraction = out.percent / 100.0;
  out.signed_fraction = out.direction == Direction::kUp ? out.fraction : -out.fraction;
  return out;
}

}  // namespace servoflow::pwm_map
