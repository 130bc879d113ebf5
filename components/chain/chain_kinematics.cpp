#include "chain/chain_kinematics.hpp"

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <utility>

#include "chain/chain_model_impl.hpp"
#include "kinematics/euler_zyx.hpp"

namespace servoflow::chain {

struct ChainKinematics::Solvers {
  explicit Solvers(const KDL::Chain& c)
      : chain(c), fk(chain), jac_solver(chain), q(chain.getNrOfJoints()), jac(chain.getNrOfJoints()) {}
  KDL::Chain chain;  // own copy: the solvers below keep a reference to it
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac_solver;
  KDL::JntArray q;
  KDL::Jacobian jac;
  KDL::Frame frame;
};

Eigen::Vector3d euler_zyx_of(const Eigen::Matrix3d& r) {
  const double c = std::hypot(r(0, 0), r(1, 0));  // |cos θ|
  const double theta = std::atan2(-r(2, 0), c);
  if (c < 1e-12) return Eigen::Vector3d(0.0, theta, std::atan2(-r(0, 1), r(1, 1)));
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), theta, std::atan2(r(1, 0), r(0, 0)));
}

ChainKinematics::ChainKinematics(const ChainModel& model)
    : solvers_(std::make_unique<Solvers>(model.impl().chain)),
      dof_(model.dof()),
      jacobian_(Jacobian::Zero(6, model.dof())),
      q_s_(Eigen::VectorXd::Zero(model.dof())),
      qd_s_(Eigen::VectorXd::Zero(model.dof())) {}

ChainKinematics::~ChainKinematics() = default;
ChainKinematics::ChainKinematics(ChainKinematics&&) noexcept = default;
ChainKinematics& ChainKinematics::operator=(ChainKinematics&&) noexcept = default;

const TipState& ChainKinematics::forward(const Eigen::Ref<const Eigen::VectorXd>& q) {
  Solvers& s = *solvers_;
  to_kdl(q, s.q);
  s.fk.JntToCart(s.q, s.frame);
  for (int i = 0; i < 3; ++i) {
    tip_.position(i) = s.frame.p(i);
    for (int j = 0; j < 3; ++j) tip_.rotation(i, j) = s.frame.M(i, j);
  }
  tip_.pose.head<3>() = tip_.position;
  tip_.pose.tail<3>() = euler_zyx_of(tip_.rotation);
  tip_.twist.setZero();
  tip_.pose_rate.setZero();
  tip_.euler_singular = std::abs(std::cos(tip_.pose(4))) < 1e-9;
  return tip_;
}

const TipState& ChainKinematics::forward(const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& qd) {
  forward(q);
  jacobian(q);
  tip_.twist.noalias() = jacobian_ * qd;
  tip_.pose_rate.head<3>() = tip_.twist.head<3>();
  if (!tip_.euler_singular) {
    // ω_body = P(ψ, θ) Θ̇ with ω_body = Rᵀ ω (euler_zyx.hpp), so Θ̇ = P⁻¹ Rᵀ ω.
    const Eigen::Matrix3d p = kinematics::euler_rate_matrix(tip_.pose(3), tip_.pose(4));
    tip_.pose_rate.tail<3>() = p.inverse() * (tip_.rotation.transpose() * tip_.twist.tail<3>());
  }
  return tip_;
}

const Jacobian& ChainKinematics::jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) {
  Solvers& s = *solvers_;
  to_kdl(q, s.q);
  s.jac_solver.JntToJac(s.q, s.jac);
  jacobian_ = s.jac.data;
  return jacobian_;
}

bool ChainKinematics::pose_acceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdd, Vector6d& out) {
  const double h = 1e-3 / std::max(1.0, qd.cwiseAbs().maxCoeff());
  out.setZero();
  bool regular = true;
  for (const auto& [s, w] : {std::pair{h, 8.0}, std::pair{-h, -8.0}, std::pair{2.0 * h, -1.0}, std::pair{-2.0 * h, 1.0}}) {
    q_s_ = q + s * qd;
    qd_s_ = qd + s * qdd;
    const TipState& t = forward(q_s_, qd_s_);
    regular = regular && !t.euler_singular;
    out += w * t.pose_rate;
  }
  out /= 12.0 * h;
  if (!regular) out.setZero();
  return regular;
}

}  // namespace servoflow::chain
