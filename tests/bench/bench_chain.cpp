// Cost per call of the chain components on the six-joint arm (graphs/arm6) and the two-link
// arm (graphs/two_link/robot_chain.yaml), for sizing the chain graphs: a plant RK4 step is four
// forward dynamics (CRBA + RNE + Cholesky); dτ/dt is four RNE passes. Prints medians of
// batches; asserts nothing.
//
//   build/bin/bench_chain [--batches N]

#include <chain/chain_dynamics.hpp>
#include <chain/chain_ik.hpp>
#include <chain/chain_kinematics.hpp>
#include <chain/chain_plant.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <vector>

#include "../unit/chain/robot_file.hpp"

namespace {

using namespace servoflow;
using Eigen::VectorXd;

int g_batches = 21;

// Median over batches of the time per call, µs.
double time_us(int calls, const std::function<void()>& f) {
  std::vector<double> per_call;
  for (int b = 0; b < g_batches; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < calls; ++k) f();
    per_call.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / calls);
  }
  std::sort(per_call.begin(), per_call.end());
  return per_call[per_call.size() / 2];
}

void bench(const char* name, const std::string& robot_file) {
  const servoflow_test::RobotFile file = servoflow_test::read_robot_file(robot_file);
  const chain::ChainModel model = servoflow_test::load_chain(file);
  const int n = model.dof();
  chain::ChainKinematics kin(model);
  chain::ChainDynamics dyn(model, Eigen::Vector3d(0.0, 0.0, -9.81));
  chain::ChainPlant plant(model, chain::match_drives(model, file.description), chain::ChainPlantConfig{});
  chain::IkConfig ik_config;
  if (n < 6) ik_config.weights << 1, 0, 1, 0, 0, 0;
  chain::ChainIk ik(model, ik_config);
  VectorXd q = VectorXd::LinSpaced(n, 0.3, -0.4), qd = VectorXd::Constant(n, 0.5), qdd = VectorXd::Constant(n, 1.0);
  VectorXd qddd = VectorXd::Constant(n, 2.0), tau(n), rate(n), zero = VectorXd::Zero(n), v = VectorXd::Constant(n, 1.0);
  Eigen::MatrixXd m(n, n);
  chain::ChainPlant::State s = plant.make_state();
  chain::ChainPlant::Outputs o = plant.make_outputs();
  plant.consistent_state(q, qd, zero, s);
  // IK along a slow path: each call solves the next sample from the last solution (warm start).
  VectorXd q_ik = q;
  double phase = 0.0;
  const VectorXd q_path = q;
  std::printf("%s (%d joints), us per call:\n", name, n);
  std::printf("  forward kinematics (pose)     %7.3f\n", time_us(20000, [&] { kin.forward(q); }));
  std::printf("  forward kinematics + twist    %7.3f\n", time_us(20000, [&] { kin.forward(q, qd); }));
  std::printf("  Jacobian                      %7.3f\n", time_us(20000, [&] { kin.jacobian(q); }));
  std::printf("  IK, warm start, 1 ms steps    %7.3f\n", time_us(2000, [&] {
                phase += 1e-3;
                VectorXd target_q = q_path;
                target_q(0) += 0.3 * std::sin(phase);
                ik.solve(kin.forward(target_q).pose, q_ik);
              }));
  std::printf("  RNE tau(q, qd, qdd)           %7.3f\n", time_us(20000, [&] { dyn.inverse_dynamics(q, qd, qdd, tau); }));
  std::printf("  mass matrix (CRBA)            %7.3f\n", time_us(20000, [&] { dyn.mass_matrix(q, m); }));
  std::printf("  dtau/dt (4 RNE)               %7.3f\n", time_us(5000, [&] { dyn.inverse_dynamics_rate(q, qd, qdd, qddd, rate); }));
  std::printf("  forward dynamics              %7.3f\n", time_us(10000, [&] { dyn.forward_dynamics(q, qd, tau, zero, rate); }));
  std::printf("  plant RK4 step                %7.3f\n", time_us(5000, [&] { plant.step(s, v, 1e-5); }));
  std::printf("  plant outputs + dtau/dt       %7.3f\n", time_us(5000, [&] {
                plant.outputs(s, o);
                plant.load_torque_rate(s, v, rate);
              }));
}

}  // namespace

int main(int argc, char** argv) {
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--batches") == 0 && a + 1 < argc) {
      g_batches = std::max(1, std::atoi(argv[++a]));
    } else {
      std::fprintf(stderr, "usage: %s [--batches N]\n", argv[0]);
      return std::strcmp(argv[a], "--help") == 0 ? 0 : 2;
    }
  }
  bench("graphs/arm6 (UR5e)", SERVOFLOW_SOURCE_DIR "/graphs/arm6/robot.yaml");
  bench("graphs/two_link", SERVOFLOW_SOURCE_DIR "/graphs/two_link/robot_chain.yaml");
  return 0;
}
