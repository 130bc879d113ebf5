#include <kinematics/cable_robot.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace servoflow::kinematics {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// Below this a cable has no direction; its row is left at zero instead of producing NaN.
constexpr double kMinLength = 1e-12;

bool all_finite(const Vector6d& v) { return v.allFinite(); }

struct PoseParts {
  Eigen::Vector3d p;
  Eigen::Matrix3d r;
  Eigen::Matrix3d e;  // P
};

PoseParts split(const Vector6d& x) {
  return {x.head<3>(), rotation_zyx(x[3], x[4], x[5]), euler_rate_matrix(x[3], x[4])};
}

}  // namespace

CableRobotGeometry make_icasbot_geometry(ZAxis z_axis) {
  constexpr double kAnchorRadius = 0.60;
  constexpr double kPlatformRadius = 0.12;
  constexpr double kCentres[3] = {90.0, 210.0, 330.0};
  CableRobotGeometry g;
  g.drum_radius = 0.015;
  g.z_axis = z_axis;
  for (double c : kCentres) {
    for (int s : {-1, 1}) {
      const double a = (c + s * 10.0) * kDeg;
      const double b = (c + s * 50.0) * kDeg;
      g.anchors.emplace_back(kAnchorRadius * std::cos(a), kAnchorRadius * std::sin(a), 0.0);
      g.platform_points.emplace_back(kPlatformRadius * std::cos(b), kPlatformRadius * std::sin(b), 0.0);
    }
  }
  return g;
}

Vector6d icasbot_home_pose(ZAxis z_axis) {
  Vector6d x = Vector6d::Zero();
  x[2] = 0.85 * gravity_sign(z_axis);
  return x;
}

CableRobot::CableRobot(CableRobotGeometry geometry, const Vector6d& reference_pose)
    : geometry_(std::move(geometry)) {
  validate();
  if (!all_finite(reference_pose)) throw std::invalid_argument("CableRobot: reference pose is not finite");
  q0_.resize(static_cast<Eigen::Index>(cable_count()));
  cable_lengths(reference_pose, q0_);
}

CableRobot::CableRobot(CableRobotGeometry geometry, const Eigen::VectorXd& reference_lengths)
    : geometry_(std::move(geometry)), q0_(reference_lengths) {
  validate();
  if (q0_.size() != static_cast<Eigen::Index>(cable_count()))
    throw std::invalid_argument("CableRobot: reference_lengths has " + std::to_string(q0_.size()) +
                                " entries for " + std::to_string(cable_count()) + " cables");
  if (!q0_.allFinite()) throw std::invalid_argument("CableRobot: reference_lengths not finite");
}

void CableRobot::validate() const {
  const auto& g = geometry_;
  if (g.anchors.size() < 6)
    throw std::invalid_argument("CableRobot: need at least 6 cables for a 6-DOF pose, got " +
                                std::to_string(g.anchors.size()));
  if (g.platform_points.size() != g.anchors.size())
    throw std::invalid_argument("CableRobot: " + std::to_string(g.anchors.size()) + " anchors but " +
                                std::to_string(g.platform_points.size()) + " platform points");
  if (!(g.drum_radius > 0.0) || !std::isfinite(g.drum_radius))
    throw std::invalid_argument("CableRobot: drum_radius must be positive (m)");
  for (std::size_t i = 0; i < g.anchors.size(); ++i)
    if (!g.anchors[i].allFinite() || !g.platform_points[i].allFinite())
      throw std::invalid_argument("CableRobot: non-finite anchor or platform point " + std::to_string(i));
}

double CableRobot::cable_row(std::size_t i, const Vector6d& x, const Eigen::Matrix3d& r,
                             const Eigen::Matrix3d& p, Vector6d& row) const {
  const Eigen::Vector3d& b = geometry_.platform_points[i];
  const Eigen::Vector3d l = geometry_.anchors[i] - x.head<3>() - r * b;
  const double q = l.norm();
  if (q < kMinLength) {
    row.setZero();
    return q;
  }
  const Eigen::Vector3d u = l / q;
  // d(R b)/dTheta = -R [b]x P (R(Theta + dTheta) = R (I + [P dTheta]x)), hence
  // dq/dTheta = u^T R [b]x P = -(P^T (b x R^T u))^T and dq/dp = -u^T.
  const Eigen::Vector3d v = r.transpose() * u;
  row.head<3>() = -u;
  row.tail<3>() = -p.transpose() * b.cross(v);
  return q;
}

void CableRobot::cable_lengths(const Vector6d& x, Eigen::Ref<Eigen::VectorXd> q) const {
  assert(q.size() == static_cast<Eigen::Index>(cable_count()));
  const Eigen::Matrix3d r = rotation_zyx(x[3], x[4], x[5]);
  for (std::size_t i = 0; i < cable_count(); ++i)
    q[static_cast<Eigen::Index>(i)] =
        (geometry_.anchors[i] - x.head<3>() - r * geometry_.platform_points[i]).norm();
}

void CableRobot::jacobian(const Vector6d& x, Eigen::Ref<MatrixX6d> s_j) const {
  assert(s_j.rows() == static_cast<Eigen::Index>(cable_count()));
  const PoseParts pp = split(x);
  Vector6d row;
  for (std::size_t i = 0; i < cable_count(); ++i) {
    cable_row(i, x, pp.r, pp.e, row);
    s_j.row(static_cast<Eigen::Index>(i)) = row.transpose();
  }
}

void CableRobot::cable_row_dot(std::size_t i, const Vector6d& x, const Vector6d& x_dot,
                               const Eigen::Matrix3d& r, const Eigen::Matrix3d& p,
                               const Eigen::Matrix3d& p_dot, Vector6d& row, Vector6d& row_dot) const {
  // Row i is -[u; P^T (b x v)] with u = L/|L|, L = A - p - R b, v = R^T u. Differentiating:
  //   L_dot = -p_dot - R (w x b),   w = P Theta_dot (body rate),
  //   u_dot = (I - u u^T) L_dot / q,
  //   v_dot = -w x v + R^T u_dot    (from R_dot = R [w]x),
  //   row_dot = -[u_dot; P_dot^T (b x v) + P^T (b x v_dot)].
  const Eigen::Vector3d& b = geometry_.platform_points[i];
  const Eigen::Vector3d l = geometry_.anchors[i] - x.head<3>() - r * b;
  const double q = l.norm();
  if (q < kMinLength) {
    row.setZero();
    row_dot.setZero();
    return;
  }
  const Eigen::Vector3d w = p * x_dot.tail<3>();
  const Eigen::Vector3d u = l / q;
  const Eigen::Vector3d v = r.transpose() * u;
  const Eigen::Vector3d l_dot = -x_dot.head<3>() - r * w.cross(b);
  const Eigen::Vector3d u_dot = (l_dot - u * u.dot(l_dot)) / q;
  const Eigen::Vector3d v_dot = -w.cross(v) + r.transpose() * u_dot;
  row.head<3>() = -u;
  row.tail<3>() = -p.transpose() * b.cross(v);
  row_dot.head<3>() = -u_dot;
  row_dot.tail<3>() = -(p_dot.transpose() * b.cross(v) + p.transpose() * b.cross(v_dot));
}

void CableRobot::jacobian_dot(const Vector6d& x, const Vector6d& x_dot,
                              Eigen::Ref<MatrixX6d> s_j_dot) const {
  assert(s_j_dot.rows() == static_cast<Eigen::Index>(cable_count()));
  const PoseParts pp = split(x);
  const Eigen::Matrix3d p_dot = euler_rate_matrix_dot(x[3], x[4], x_dot[3], x_dot[4]);
  Vector6d row, row_dot;
  for (std::size_t i = 0; i < cable_count(); ++i) {
    cable_row_dot(i, x, x_dot, pp.r, pp.e, p_dot, row, row_dot);
    s_j_dot.row(static_cast<Eigen::Index>(i)) = row_dot.transpose();
  }
}

void CableRobot::drum_angles(const Vector6d& x, Eigen::Ref<Eigen::VectorXd> beta) const {
  cable_lengths(x, beta);
  beta = (q0_ - beta) / geometry_.drum_radius;
}

void CableRobot::drum_rates(const Vector6d& x, const Vector6d& x_dot,
                            Eigen::Ref<Eigen::VectorXd> beta_dot) const {
  assert(beta_dot.size() == static_cast<Eigen::Index>(cable_count()));
  const PoseParts pp = split(x);
  Vector6d row;
  for (std::size_t i = 0; i < cable_count(); ++i) {
    cable_row(i, x, pp.r, pp.e, row);
    beta_dot[static_cast<Eigen::Index>(i)] = -row.dot(x_dot) / geometry_.drum_radius;
  }
}

void CableRobot::drum_accelerations(const Vector6d& x, const Vector6d& x_dot, const Vector6d& x_ddot,
                                    Eigen::Ref<Eigen::VectorXd> beta_ddot) const {
  assert(beta_ddot.size() == static_cast<Eigen::Index>(cable_count()));
  // Eq. (5): q_ddot = dS_J/dt X_dot + S_J X_ddot, row by row (no m x 6 scratch matrix).
  const PoseParts pp = split(x);
  const Eigen::Matrix3d p_dot = euler_rate_matrix_dot(x[3], x[4], x_dot[3], x_dot[4]);
  Vector6d row, row_dot;
  for (std::size_t i = 0; i < cable_count(); ++i) {
    cable_row_dot(i, x, x_dot, pp.r, pp.e, p_dot, row, row_dot);
    beta_ddot[static_cast<Eigen::Index>(i)] = -(row_dot.dot(x_dot) + row.dot(x_ddot)) / geometry_.drum_radius;
  }
}

void CableRobot::lengths_from_drum_angles(const Eigen::Ref<const Eigen::VectorXd>& beta,
                                          Eigen::Ref<Eigen::VectorXd> q) const {
  assert(beta.size() == q0_.size() && q.size() == q0_.size());
  q = q0_ - geometry_.drum_radius * beta;
}

const char* to_string(FkStatus status) {
  switch (status) {
    case FkStatus::kConverged: return "converged";
    case FkStatus::kMaxIterations: return "max_iterations";
    case FkStatus::kStalled: return "stalled";
    case FkStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

CableForwardKinematics::CableForwardKinematics(CableRobot robot, FkOptions options)
    : robot_(std::move(robot)), options_(options) {
  if (options_.max_iterations < 1) throw std::invalid_argument("CableForwardKinematics: max_iterations < 1");
  if (!(options_.residual_tolerance > 0.0))
    throw std::invalid_argument("CableForwardKinematics: residual_tolerance must be > 0 (m)");
  if (!(options_.step_tolerance >= 0.0)) throw std::invalid_argument("CableForwardKinematics: step_tolerance < 0");
  if (!(options_.initial_damping > 0.0) || !(options_.max_damping > options_.initial_damping))
    throw std::invalid_argument("CableForwardKinematics: need 0 < initial_damping < max_damping");
}

double CableForwardKinematics::evaluate(const Eigen::Ref<const Eigen::VectorXd>& lengths, const Vector6d& x,
                                        Matrix6d* h, Vector6d* g, double* max_residual) const {
  const Eigen::Matrix3d r = rotation_zyx(x[3], x[4], x[5]);
  const Eigen::Matrix3d p = euler_rate_matrix(x[3], x[4]);
  if (h) h->setZero();
  if (g) g->setZero();
  double cost = 0.0, worst = 0.0;
  Vector6d row;
  for (std::size_t i = 0; i < robot_.cable_count(); ++i) {
    const double res = robot_.cable_row(i, x, r, p, row) - lengths[static_cast<Eigen::Index>(i)];
    cost += res * res;
    worst = std::max(worst, std::abs(res));
    if (h) h->noalias() += row * row.transpose();
    if (g) *g += res * row;
  }
  if (max_residual) *max_residual = worst;
  return cost;
}

FkResult CableForwardKinematics::solve(const Eigen::Ref<const Eigen::VectorXd>& lengths,
                                       const Vector6d& initial_guess) const {
  FkResult out;
  out.pose = initial_guess;
  if (lengths.size() != static_cast<Eigen::Index>(robot_.cable_count()) || !lengths.allFinite() ||
      !(lengths.array() > 0.0).all() || !all_finite(initial_guess)) {
    out.status = FkStatus::kInvalidInput;
    return out;
  }
  Vector6d x = initial_guess;
  Matrix6d h;
  Vector6d g;
  double worst = 0.0;
  double cost = evaluate(lengths, x, &h, &g, &worst);
  double lambda = options_.initial_damping;
  Eigen::LDLT<Matrix6d> ldlt;
  out.status = FkStatus::kMaxIterations;
  int it = 0;
  for (; it < options_.max_iterations; ++it) {
    if (worst <= options_.residual_tolerance) {
      out.status = FkStatus::kConverged;
      break;
    }
    // Marquardt scaling: damping proportional to diag(J^T J) keeps metres and radians comparable.
    Matrix6d a = h;
    const double floor = 1e-12 * (h.trace() / 6.0 + 1e-300);
    for (int k = 0; k < 6; ++k) a(k, k) += lambda * (h(k, k) + floor);
    ldlt.compute(a);
    const Vector6d step = -ldlt.solve(g);
    if (!step.allFinite() || step.norm() <= options_.step_tolerance * (1.0 + x.norm())) {
      out.status = FkStatus::kStalled;
      break;
    }
    const Vector6d trial = x + step;
    const double trial_cost = evaluate(lengths, trial, nullptr, nullptr, nullptr);
    if (trial_cost < cost) {
      x = trial;
      cost = evaluate(lengths, x, &h, &g, &worst);
      lambda = std::max(lambda / 3.0, 1e-15);
    } else {
      lambda *= 4.0;
      if (lambda > options_.max_damping) {
        out.status = FkStatus::kStalled;
        break;
      }
    }
  }
  if (out.status == FkStatus::kMaxIterations && worst <= options_.residual_tolerance)
    out.status = FkStatus::kConverged;
  out.iterations = it;
  out.pose = x;
  out.residual = worst;
  out.converged = out.status == FkStatus::kConverged;
  return out;
}

}  // namespace servoflow::kinematics
