// Cross-check of the closed-form two-link dynamics against Orocos KDL's recursive algorithms,
// an implementation written independently of ours.
#include <dynamics/two_link_arm.hpp>

#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

#include <random>

namespace {

using servoflow::dynamics::MassModel;
using servoflow::dynamics::TwoLinkArm;
using servoflow::dynamics::TwoLinkArmModel;
using Vector2 = Eigen::Vector2d;

// Planar chain in the x-y plane, joints about z, links along x, gravity along -y. KDL expresses
// a segment's inertia in the segment's tip frame, i.e. at the far end of the link.
KDL::Chain make_chain(const TwoLinkArmModel& m) {
  auto link = [&](double length, double mass) {
    KDL::RigidBodyInertia inertia;
    if (m.mass_model == MassModel::kPoint) {
      inertia = KDL::RigidBodyInertia(mass, KDL::Vector::Zero(), KDL::RotationalInertia::Zero());
    } else {
      const double i = mass * length * length / 12.0;
      inertia = KDL::RigidBodyInertia(mass, KDL::Vector(-0.5 * length, 0.0, 0.0),
                                      KDL::RotationalInertia(0.0, i, i, 0.0, 0.0, 0.0));
    }
    return KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(length, 0.0, 0.0)),
                        inertia);
  };
  KDL::Chain chain;
  chain.addSegment(link(m.l1, m.m1));
  chain.addSegment(link(m.l2, m.m2));
  return chain;
}

Vector2 to_eigen(const KDL::JntArray& a) { return Vector2(a(0), a(1)); }

KDL::JntArray to_kdl(const Vector2& v) {
  KDL::JntArray a(2);
  a(0) = v(0);
  a(1) = v(1);
  return a;
}

class TwoLinkArmKdl : public ::testing::TestWithParam<MassModel> {};

TEST_P(TwoLinkArmKdl, MatchesKdlDynParamAndRne) {
  TwoLinkArmModel model;
  model.l1 = 1.1;
  model.l2 = 0.7;
  model.m1 = 1.4;
  model.m2 = 0.6;
  model.mass_model = GetParam();
  const TwoLinkArm arm(model);

  const KDL::Chain chain = make_chain(model);  // ChainDynParam keeps a reference to it
  const KDL::Vector grav(0.0, -model.g, 0.0);
  KDL::ChainDynParam dyn(chain, grav);
  KDL::ChainIdSolver_RNE rne(chain, grav);

  std::mt19937 rng(20240521);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  KDL::JntSpaceInertiaMatrix m_kdl(2);
  KDL::JntArray c_kdl(2);
  KDL::JntArray g_kdl(2);
  KDL::JntArray tau_kdl(2);
  KDL::Wrenches no_wrench(chain.getNrOfSegments(), KDL::Wrench::Zero());

  for (int n = 0; n < 100; ++n) {
    const Vector2 q(u(rng), u(rng));
    const Vector2 qd(u(rng), u(rng));
    const Vector2 qdd(u(rng), u(rng));
    const KDL::JntArray kq = to_kdl(q);
    const KDL::JntArray kqd = to_kdl(qd);
    const KDL::JntArray kqdd = to_kdl(qdd);

    ASSERT_GE(dyn.JntToMass(kq, m_kdl), 0);
    ASSERT_GE(dyn.JntToCoriolis(kq, kqd, c_kdl), 0);
    ASSERT_GE(dyn.JntToGravity(kq, g_kdl), 0);
    ASSERT_GE(rne.CartToJnt(kq, kqd, kqdd, no_wrench, tau_kdl), 0);

    const Eigen::Matrix2d m = arm.mass_matrix(q);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(m(i, j), m_kdl(i, j), 1e-12) << "M(" << i << "," << j << ") at n=" << n;
      }
    }
    EXPECT_LT((arm.coriolis(q, qd) - to_eigen(c_kdl)).norm(), 1e-11) << "n=" << n;
    EXPECT_LT((arm.gravity(q) - to_eigen(g_kdl)).norm(), 1e-11) << "n=" << n;
    EXPECT_LT((arm.inverse_dynamics(q, qd, qdd) - to_eigen(tau_kdl)).norm(), 1e-11) << "n=" << n;
  }
}

INSTANTIATE_TEST_SUITE_P(MassModels, TwoLinkArmKdl,
                         ::testing::Values(MassModel::kPoint, MassModel::kRod),
                         [](const ::testing::TestParamInfo<MassModel>& info) {
                           return info.param == MassModel::kPoint ? std::string("Point")
                                                                  : std::string("Rod");
                         });

}  // namespace
