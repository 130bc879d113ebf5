#pragma once

#include <dynamics/cable_platform.hpp>
#include <kinematics/cable_robot.hpp>
#include <motor/drum_motor.hpp>
#include <motor/physical_drum_motor.hpp>

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

// Header-only, but it calls the kinematics library (FK, Jacobians): link servoflow::kinematics.

namespace servoflow::plants {

using kinematics::Matrix6d;
using kinematics::Vector6d;

// Parameters of the simulated six-cable ICaSbot. reference_pose: where every drum angle is 0
// (q0 = q(reference_pose)); substep (s): integration step inside step(); encoder_counts_per_rev:
// 2400 (600-line encoder read in quadrature by the paper's PCB); load_cell_noise_std (N): std of the
// Gaussian noise on each load-cell tension, drawn from std::mt19937_64 seeded with `seed`.
// motor_model: `motors` (the Table 3 inverse) or `physical_motors` (identified DC motors).
struct CableRobotPlantParams {
  kinematics::CableRobotGeometry geometry = kinematics::make_icasbot_geometry();
  Vector6d reference_pose = kinematics::icasbot_home_pose();
  dynamics::CablePlatformParams platform{};
  std::array<motor::DrumMotorParams, 6> motors = {
      motor::icasbot_drum_motor_params(0), motor::icasbot_drum_motor_params(1),
      motor::icasbot_drum_motor_params(2), motor::icasbot_drum_motor_params(3),
      motor::icasbot_drum_motor_params(4), motor::icasbot_drum_motor_params(5)};
  motor::DrumMotorModel motor_model = motor::DrumMotorModel::table_inverse;
  std::array<motor::PhysicalDrumMotorParams, 6> physical_motors{};
  double substep = 2.0e-4;
  int encoder_counts_per_rev = 2400;
  double load_cell_noise_std = 0.0;
  std::uint64_t seed = 1;
  kinematics::FkOptions fk{};
};

// True state after the last step (SI units; drum quantities per cable).
struct CableRobotPlantState {
  double time = 0.0;
  Vector6d pose = Vector6d::Zero();        // X (m, rad)
  Vector6d pose_rate = Vector6d::Zero();   // X_dot
  Vector6d pose_accel = Vector6d::Zero();  // X_ddot
  Vector6d drum_angle = Vector6d::Zero();  // beta (rad), > 0 wound in
  Vector6d drum_speed = Vector6d::Zero();
  Vector6d drum_accel = Vector6d::Zero();
  Vector6d tension = Vector6d::Zero();      // N
  Vector6d load_torque = Vector6d::Zero();  // r T (N m), what each drum motor carries
  unsigned stuck_mask = 0;  // bit i: drum i held by its gearbox (dead band)
  bool slack = false;       // some tension <= 0: the rigid-cable model is outside its validity
  bool fk_failed = false;   // forward kinematics did not converge on some substep (pose = best found)
  double fk_residual = 0.0; // m, worst over the last step
};

struct CableRobotSensors {
  std::array<std::int64_t, 6> encoder_counts{};  // floor(beta * counts_per_rev / 2 pi)
  Vector6d load_cell_tension = Vector6d::Zero();  // N, true tension + seeded Gaussian noise
};

// Six drum motors (motor::DrumMotor, consistent with Tables 2-3), rigid inextensible cables and the
// rigid platform of Eq. (1), integrated together.
//
// Input: signed duty per motor (fraction [-1, 1], + winds; pwm_map::PwmCommand::signed_fraction)
// held over step(dt). Outputs: CableRobotPlantState (truth) and CableRobotSensors.
//
// Modelling choice. With six rigid cables the platform has no freedom of its own: the drum angles
// fix the cable lengths q = q0 - r beta and forward kinematics fixes the pose, so the state is the
// drums (beta, beta_dot) alone and the platform is kinematically driven. The cables are not a
// one-way street, though: their tensions load the drums. Each substep solves the coupled rigid
// system exactly, in one 6 x 6 linear solve, instead of lagging the tension by a step:
//     J_i beta_ddot_i = tau_m,i(u_i, beta_dot_i) - r T_i            (moving drums; stuck: beta_ddot_i = 0)
//     S_J X_ddot + dS_J/dt X_dot = -r beta_ddot                       (cable constraint, Eq. 5)
//     D X_ddot + C + g = -S_J^T T                                     (platform, Eq. 1)
// which eliminates to [D S_J^-1 diag(r^2 s_i / J_i) + S_J^T] T = D S_J^-1 (diag(r s_i / J_i) tau_m +
// dS_J/dt X_dot) - C - g, s_i = 1 for a moving drum. So the tensions are the inverse dynamics of the
// actual motion, the load torque r T is fed back into each drum, and the platform's inertia is felt
// by the motors. A held drum releases when its motor's breakaway test passes under the solved
// load. A negative tension is reported (state.slack), not modelled: a slack cable would need a
// different (free-flight) model. Drums integrate semi-implicitly (see DrumMotor).
// Physical motors (motor_model: physical): the armature current advances first in each substep;
// the moving drum's balance J beta_ddot = drive - k r T (k = 1 + sgn(beta_dot) mu_k: the load
// friction, for T > 0) stays linear in T, so the same solve holds with r^2 s_i k_i / J_i.
//
// The constructor allocates (geometry, FK) and throws std::invalid_argument on bad parameters;
// reset() and step() do not allocate and do not throw.
class CableRobotPlant {
 public:
  explicit CableRobotPlant(const CableRobotPlantParams& params = {})
      : p_(params),
        robot_(p_.geometry, p_.reference_pose),
        fk_(robot_, p_.fk),
        platform_(p_.platform),
        motors_{motor::DrumMotor(p_.motors[0]), motor::DrumMotor(p_.motors[1]), motor::DrumMotor(p_.motors[2]),
                motor::DrumMotor(p_.motors[3]), motor::DrumMotor(p_.motors[4]), motor::DrumMotor(p_.motors[5])},
        physical_{motor::PhysicalDrumMotor(p_.physical_motors[0]), motor::PhysicalDrumMotor(p_.physical_motors[1]),
                  motor::PhysicalDrumMotor(p_.physical_motors[2]), motor::PhysicalDrumMotor(p_.physical_motors[3]),
                  motor::PhysicalDrumMotor(p_.physical_motors[4]), motor::PhysicalDrumMotor(p_.physical_motors[5])},
        is_physical_(p_.motor_model == motor::DrumMotorModel::physical) {
    if (robot_.cable_count() != 6)
      throw std::invalid_argument("CableRobotPlant: the coupled solve needs exactly 6 cables");
    if (p_.platform.z_axis != p_.geometry.z_axis)
      throw std::invalid_argument("CableRobotPlant: platform.z_axis and geometry.z_axis differ");
    if (!(p_.substep > 0.0)) throw std::invalid_argument("CableRobotPlant: substep must be > 0 (s)");
    if (p_.encoder_counts_per_rev < 1) throw std::invalid_argument("CableRobotPlant: encoder_counts_per_rev < 1");
    if (!(p_.load_cell_noise_std >= 0.0)) throw std::invalid_argument("CableRobotPlant: load_cell_noise_std < 0");
    reset(p_.reference_pose);
  }

  const CableRobotPlantParams& params() const { return p_; }
  const kinematics::CableRobot& robot() const { return robot_; }
  const CableRobotPlantState& state() const { return s_; }
  const CableRobotSensors& sensors() const { return sensors_; }
  const motor::DrumMotor& drum_motor(int i) const { return motors_[static_cast<std::size_t>(i)]; }
  const motor::PhysicalDrumMotor& physical_drum_motor(int i) const { return physical_[static_cast<std::size_t>(i)]; }

  // Platform at `pose` and at rest, every drum held; re-seeds the load-cell noise.
  void reset(const Vector6d& pose) {
    Eigen::Matrix<double, 6, 1> beta;
    robot_.drum_angles(pose, beta);
    for (int i = 0; i < 6; ++i) {
      motors_[static_cast<std::size_t>(i)].reset(beta[i]);
      physical_[static_cast<std::size_t>(i)].reset(beta[i]);
    }
    rng_.seed(p_.seed);
    noise_.reset();
    s_ = CableRobotPlantState{};
    s_.pose = pose;
    last_h_ = 0.0;
    evaluate(Vector6d::Zero());
    sample_sensors();
  }

  void step(const Vector6d& duty, double dt) {
    if (!(dt > 0.0)) return;
    const int n = std::max(1, static_cast<int>(std::ceil(dt / p_.substep - 1e-9)));
    const double h = dt / n;
    s_.fk_failed = false;
    s_.fk_residual = 0.0;
    for (int k = 0; k < n; ++k) {
      // The kinematics of a drum state do not depend on the duty: the previous step's final
      // evaluation is reused for the first substep (it is of the same drum state).
      if (!kinematics_current_) update_kinematics();
      if (is_physical_)
        for (int i = 0; i < 6; ++i) physical_[static_cast<std::size_t>(i)].update_current(duty[i], h);
      solve_dynamics(duty);
      for (int i = 0; i < 6; ++i) {
        if (is_physical_) physical_[static_cast<std::size_t>(i)].advance(s_.drum_accel[i], h);
        else motors_[static_cast<std::size_t>(i)].advance(s_.drum_accel[i], h);
      }
      kinematics_current_ = false;
      last_h_ = h;
    }
    s_.time += dt;
    evaluate(duty);  // publish pose, rates and tensions consistent with the final drum state
    sample_sensors();
  }

 private:
  // Pose from the drums, then the coupled tension / acceleration solve for the current drum state.
  void evaluate(const Vector6d& duty) {
    update_kinematics();
    solve_dynamics(duty);
  }

  // Pose by forward kinematics, started from the pose predicted over the last substep
  // (X + h X_dot, which leaves LM one or two iterations), then the Jacobian, its derivative and
  // the platform terms: everything that depends on the drum state alone.
  void update_kinematics() {
    const double r = robot_.drum_radius();
    for (int i = 0; i < 6; ++i) {
      const motor::DrumMotorState& ms = drum_state(i);
      s_.drum_angle[i] = ms.angle;
      s_.drum_speed[i] = ms.speed;
    }
    robot_.lengths_from_drum_angles(s_.drum_angle, lengths_);
    const Vector6d guess = s_.pose + last_h_ * s_.pose_rate;
    const kinematics::FkResult fk = fk_.solve(lengths_, guess.allFinite() ? guess : s_.pose);
    s_.fk_failed = s_.fk_failed || !fk.converged;
    s_.fk_residual = std::max(s_.fk_residual, fk.residual);
    s_.pose = fk.pose;
    robot_.jacobian(s_.pose, s_j_);
    lu_.compute(s_j_);
    s_.pose_rate = lu_.solve(-r * s_.drum_speed);
    robot_.jacobian_dot(s_.pose, s_.pose_rate, s_j_dot_);
    const Matrix6d d = platform_.mass_matrix(s_.pose);
    bias_ = platform_.coriolis(s_.pose, s_.pose_rate) + platform_.gravity_vector();
    d_sinv_ = d * lu_.inverse();  // D S_J^-1
    sdot_xdot_ = s_j_dot_ * s_.pose_rate;
    kinematics_current_ = true;
  }

  // The coupled tension / drum-acceleration solve (class comment) for the current kinematics.
  void solve_dynamics(const Vector6d& duty) {
    const double r = robot_.drum_radius();
    const Matrix6d& d_sinv = d_sinv_;
    const Vector6d& bias = bias_;
    const Vector6d& sdot_xdot = sdot_xdot_;

    // A drum released by the breakaway test changes the system, so iterate (at most once per drum).
    for (int pass = 0; pass < 7; ++pass) {
      Vector6d gain = Vector6d::Zero(), drive = Vector6d::Zero(), load_gain = Vector6d::Zero();
      for (int i = 0; i < 6; ++i) {
        if (drum_state(i).stuck) continue;
        if (is_physical_) {
          const auto& m = physical_[static_cast<std::size_t>(i)];
          gain[i] = 1.0 / m.params().inertia;
          drive[i] = m.drive_torque();
          load_gain[i] = m.load_factor(1.0);  // T > 0 (a slack cable is reported, not modelled)
        } else {
          const auto& m = motors_[static_cast<std::size_t>(i)];
          gain[i] = 1.0 / m.params().inertia;
          drive[i] = m.drive_torque(duty[i], m.state().speed, m.state().direction);
          load_gain[i] = 1.0;
        }
      }
      const Vector6d load_coeff = gain.cwiseProduct(load_gain);
      const Matrix6d a = d_sinv * (r * r * load_coeff).asDiagonal() + s_j_.transpose();
      const Vector6d b = d_sinv * ((r * gain).cwiseProduct(drive) + sdot_xdot) - bias;
      s_.tension = a.partialPivLu().solve(b);
      s_.load_torque = r * s_.tension;
      bool released = false;
      for (int i = 0; i < 6; ++i) {
        if (!drum_state(i).stuck) continue;
        int dir = 0;
        if (is_physical_) {
          auto& m = physical_[static_cast<std::size_t>(i)];
          dir = m.breakaway_now(s_.load_torque[i]);
          if (dir != 0) m.release(dir);
        } else {
          auto& m = motors_[static_cast<std::size_t>(i)];
          dir = m.breakaway(duty[i], s_.load_torque[i]);
          if (dir != 0) m.release(dir);
        }
        released = released || dir != 0;
      }
      if (!released) {
        s_.drum_accel = gain.cwiseProduct(drive - load_gain.cwiseProduct(s_.load_torque));
        break;
      }
    }
    s_.pose_accel = lu_.solve(-r * s_.drum_accel - sdot_xdot);
    s_.stuck_mask = 0;
    for (int i = 0; i < 6; ++i)
      if (drum_state(i).stuck) s_.stuck_mask |= 1u << i;
    s_.slack = !(s_.tension.minCoeff() > 0.0);
  }

  const motor::DrumMotorState& drum_state(int i) const {
    return is_physical_ ? physical_[static_cast<std::size_t>(i)].state() : motors_[static_cast<std::size_t>(i)].state();
  }

  void sample_sensors() {
    const double counts_per_rad = p_.encoder_counts_per_rev / (2.0 * 3.14159265358979323846);
    for (int i = 0; i < 6; ++i) {
      sensors_.encoder_counts[static_cast<std::size_t>(i)] =
          static_cast<std::int64_t>(std::floor(s_.drum_angle[i] * counts_per_rad));
      sensors_.load_cell_tension[i] =
          s_.tension[i] + (p_.load_cell_noise_std > 0.0 ? p_.load_cell_noise_std * noise_(rng_) : 0.0);
    }
  }

  CableRobotPlantParams p_;
  kinematics::CableRobot robot_;
  kinematics::CableForwardKinematics fk_;
  dynamics::CablePlatform platform_;
  std::array<motor::DrumMotor, 6> motors_;
  std::array<motor::PhysicalDrumMotor, 6> physical_;
  bool is_physical_ = false;
  CableRobotPlantState s_;
  CableRobotSensors sensors_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  Eigen::Matrix<double, 6, 1> lengths_;
  Matrix6d s_j_, s_j_dot_, d_sinv_;
  Vector6d bias_, sdot_xdot_;
  double last_h_ = 0.0;             // the last substep (s): predicts where the next FK starts
  bool kinematics_current_ = false;  // update_kinematics() is of the current drum state
  Eigen::PartialPivLU<Matrix6d> lu_;
};

}  // namespace servoflow::plants
