#include "chain/chain_dynamics.hpp"

#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <algorithm>
#include <stdexcept>

#include "chain/chain_model_impl.hpp"

namespace servoflow::chain {

namespace {
constexpr double kRateStep = 1e-3;  // s, before scaling by the joint speed
}

struct ChainDynamics::Solvers {
  Solvers(const KDL::Chain& c, const KDL::Vector& g)
      : chain(c),
        rne(chain, g),
        dynparam(chain, g),
        q(chain.getNrOfJoints()),
        qd(chain.getNrOfJoints()),
        qdd(chain.getNrOfJoints()),
        out(chain.getNrOfJoints()),
        m(chain.getNrOfJoints()),
        no_wrench(chain.getNrOfSegments(), KDL::Wrench::Zero()) {}
  KDL::Chain chain;  // own copy: the solvers keep a reference to it
  KDL::ChainIdSolver_RNE rne;
  KDL::ChainDynParam dynparam;
  KDL::JntArray q, qd, qdd, out;
  KDL::JntSpaceInertiaMatrix m;
  KDL::Wrenches no_wrench;
};

ChainDynamics::ChainDynamics(const ChainModel& model, const Eigen::Vector3d& gravity)
    : dof_(model.dof()), gravity_(gravity) {
  if (!gravity.allFinite()) throw std::invalid_argument("ChainDynamics: gravity must be finite");
  solvers_ = std::make_unique<Solvers>(model.impl().chain, KDL::Vector(gravity.x(), gravity.y(), gravity.z()));
  tau_s_.resize(dof_);
  plus1_.resize(dof_);
  minus1_.resize(dof_);
  plus2_.resize(dof_);
  rhs_.resize(dof_);
  inertia_.resize(dof_, dof_);
  llt_ = Eigen::LLT<Eigen::MatrixXd>(dof_);
}

ChainDynamics::~ChainDynamics() = default;
ChainDynamics::ChainDynamics(ChainDynamics&&) noexcept = default;
ChainDynamics& ChainDynamics::operator=(ChainDynamics&&) noexcept = default;

void ChainDynamics::inverse_dynamics(ConstRef q, ConstRef qd, ConstRef qdd, Eigen::Ref<Eigen::VectorXd> tau) {
  Solvers& s = *solvers_;
  to_kdl(q, s.q);
  to_kdl(qd, s.qd);
  to_kdl(qdd, s.qdd);
  s.rne.CartToJnt(s.q, s.qd, s.qdd, s.no_wrench, s.out);
  tau = s.out.data;
}

void ChainDynamics::bias(ConstRef q, ConstRef qd, Eigen::Ref<Eigen::VectorXd> b) {
  Solvers& s = *solvers_;
  to_kdl(q, s.q);
  to_kdl(qd, s.qd);
  s.qdd.data.setZero();
  s.rne.CartToJnt(s.q, s.qd, s.qdd, s.no_wrench, s.out);
  b = s.out.data;
}

void ChainDynamics::mass_matrix(ConstRef q, Eigen::Ref<Eigen::MatrixXd> m) {
  Solvers& s = *solvers_;
  to_kdl(q, s.q);
  s.dynparam.JntToMass(s.q, s.m);
  m = s.m.data;
}

void ChainDynamics::coriolis(ConstRef q, ConstRef qd, Eigen::Ref<Eigen::VectorXd> c) {
  Solvers& s = *solvers_;
  to_kdl(q, s.q);
  to_kdl(qd, s.qd);
  s.dynparam.JntToCoriolis(s.q, s.qd, s.out);
  c = s.out.data;
}

void ChainDynamics::gravity(ConstRef q, Eigen::Ref<Eigen::VectorXd> g) {
  Solvers& s = *solvers_;
  to_kdl(q, s.q);
  s.dynparam.JntToGravity(s.q, s.out);
  g = s.out.data;
}

void ChainDynamics::along(double h, ConstRef q, ConstRef qd, ConstRef qdd, ConstRef qddd) {
  Solvers& s = *solvers_;
  s.q.data = q + h * qd;
  s.qd.data = qd + h * qdd;
  s.qdd.data = qdd + h * qddd;
  s.rne.CartToJnt(s.q, s.qd, s.qdd, s.no_wrench, s.out);
  tau_s_ = s.out.data;
}

void ChainDynamics::inverse_dynamics_rate(ConstRef q, ConstRef qd, ConstRef qdd, ConstRef qddd,
                                          Eigen::Ref<Eigen::VectorXd> tau_dot) {
  const double h = kRateStep / std::max(1.0, qd.cwiseAbs().maxCoeff());
  along(h, q, qd, qdd, qddd);
  plus1_ = tau_s_;
  along(-h, q, qd, qdd, qddd);
  minus1_ = tau_s_;
  along(2.0 * h, q, qd, qdd, qddd);
  plus2_ = tau_s_;
  along(-2.0 * h, q, qd, qdd, qddd);
  tau_dot = (8.0 * (plus1_ - minus1_) - (plus2_ - tau_s_)) / (12.0 * h);
}

void ChainDynamics::forward_dynamics(ConstRef q, ConstRef qd, ConstRef tau, ConstRef armature,
                                     Eigen::Ref<Eigen::VectorXd> qdd) {
  mass_matrix(q, inertia_);
  inertia_.diagonal() += armature;
  bias(q, qd, rhs_);
  rhs_ = tau - rhs_;
  llt_.compute(inertia_);
  qdd = llt_.solve(rhs_);
}

}  // namespace servoflow::chain
