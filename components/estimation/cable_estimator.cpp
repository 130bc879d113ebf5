#include <estimation/cable_estimator.hpp>

#include <cmath>
#include <stdexcept>

namespace servoflow::estimation {

CableEstimator::CableEstimator(kinematics::CableRobot robot, const CableEstimatorConfig& config)
    : config_(config),
      fk_(std::move(robot), config.fk),
      encoders_{EncoderEstimator(config.encoder), EncoderEstimator(config.encoder), EncoderEstimator(config.encoder),
                EncoderEstimator(config.encoder), EncoderEstimator(config.encoder), EncoderEstimator(config.encoder)} {
  if (fk_.robot().cable_count() != 6)
    throw std::invalid_argument("CableEstimator: exactly 6 cables supported, got " +
                                std::to_string(fk_.robot().cable_count()));
  if (config.encoder.encoder.exact || config.encoder.encoder.counts_per_rev <= 0)
    throw std::invalid_argument("CableEstimator: the encoders need counts_per_rev > 0 (counts are its input)");
  if (!config.initial_pose.allFinite()) throw std::invalid_argument("CableEstimator: initial_pose is not finite");
  if (!std::isfinite(config.load_cell_scale) || !std::isfinite(config.load_cell_offset))
    throw std::invalid_argument("CableEstimator: load_cell_scale and load_cell_offset must be finite");
  reset();
}

void CableEstimator::reset() {
  for (auto& e : encoders_) e.reset();
  est_ = CableEstimate{};
  est_.pose = config_.initial_pose;
  Eigen::Matrix<double, 6, 1> beta;
  fk_.robot().drum_angles(config_.initial_pose, beta);
  est_.drum_angle = beta;
}

const CableEstimate& CableEstimator::update(const std::array<std::int64_t, 6>& counts, const Vector6d& load_cells,
                                            double dt) noexcept {
  est_.fault = false;
  for (int i = 0; i < 6; ++i) {
    const EncoderEstimate e = encoders_[static_cast<std::size_t>(i)].update_counts(counts[static_cast<std::size_t>(i)], dt);
    est_.drum_angle[i] = e.position;
    est_.drum_speed[i] = e.velocity;
    est_.drum_accel[i] = e.acceleration;
    est_.fault = est_.fault || e.fault;
  }
  est_.tension = config_.load_cell_scale * load_cells.array() + config_.load_cell_offset;

  const kinematics::CableRobot& robot = fk_.robot();
  const double r = robot.drum_radius();
  robot.lengths_from_drum_angles(est_.drum_angle, lengths_);
  const kinematics::FkResult fk = fk_.solve(lengths_, est_.pose);
  est_.fk_converged = fk.converged;
  est_.fk_residual = fk.residual;
  est_.fk_iterations = fk.iterations;
  est_.fault = est_.fault || !fk.converged;
  if (fk.pose.allFinite()) est_.pose = fk.pose;
  robot.jacobian(est_.pose, s_j_);
  lu_.compute(s_j_);
  est_.pose_rate = lu_.solve(-r * est_.drum_speed);
  robot.jacobian_dot(est_.pose, est_.pose_rate, s_j_dot_);
  if (config_.encoder.estimate_acceleration)
    est_.pose_accel = lu_.solve(-r * est_.drum_accel - s_j_dot_ * est_.pose_rate);
  else
    est_.pose_accel.setZero();
  return est_;
}

}  // namespace servoflow::estimation
