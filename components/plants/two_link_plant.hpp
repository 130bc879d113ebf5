#pragma once

#include <dynamics/two_link_arm.hpp>
#include <motor/third_order_motor.hpp>

#include <Eigen/Core>

#include <array>

namespace servoflow::plants {

struct TwoLinkPlantConfig {
  dynamics::TwoLinkArmModel arm;                       // Table I arm, point masses
  std::array<motor::ThirdOrderMotorParams, 2> motors;  // one per joint; Table I by default
  double step = 1e-5;  // s, default RK4 step (electrical pole -100 1/s, closed loop ~270 rad/s)
};

// Plant state: joint (= load-side motor) angles and speeds, and armature currents.
struct TwoLinkPlantState {
  Eigen::Vector2d q = Eigen::Vector2d::Zero();   // rad
  Eigen::Vector2d qd = Eigen::Vector2d::Zero();  // rad/s
  Eigen::Vector2d i = Eigen::Vector2d::Zero();   // A
};

// Quantities that follow from the state alone (no feedthrough from the voltage).
struct TwoLinkPlantOutputs {
  Eigen::Vector2d qdd = Eigen::Vector2d::Zero();  // joint acceleration, rad/s²
  Eigen::Vector2d tau = Eigen::Vector2d::Zero();  // load torque M q̈ + C q̇ + G on each motor, N·m
};

// Two-link arm driven by two geared PM DC motors, integrated together so there is no algebraic
// loop between the arm's torque and the motors' acceleration:
//   (M(q) + diag(Jm/r²)) q̈ = (Km/r) i - (Bm/r²) q̇ - C(q, q̇) q̇ - G(q)
//   L di/dt = v - R i - (Kb/r) q̇
// Eliminating i gives the paper's Eq. (17) for each joint with τ = M q̈ + C q̇ + G (Eq. 18).
// Input: armature voltages v (V), held over a step (zero-order hold) by step(), or re-evaluated
// at every Runge–Kutta stage by step_closed_loop() for a continuous-time controller.
// Fixed-step classical RK4. The constructor validates (std::invalid_argument); every other
// member is const, allocation-free and does not throw.
class TwoLinkPlant {
 public:
  using State = TwoLinkPlantState;
  using Outputs = TwoLinkPlantOutputs;
  using Vector2 = Eigen::Vector2d;

  explicit TwoLinkPlant(const TwoLinkPlantConfig& config);

  const TwoLinkPlantConfig& config() const { return config_; }
  const dynamics::TwoLinkArm& arm() const { return arm_; }
  const motor::ThirdOrderMotor& motor(int joint) const { return motors_[joint]; }
  double step_size() const { return config_.step; }

  // Joint acceleration and load torque at a state.
  Outputs outputs(const State& s) const;
  // Time derivative of the state under voltage v; optionally also returns the outputs.
  State derivative(const State& s, const Vector2& v, Outputs* out = nullptr) const;
  // dτ/dt of the load torque (N·m/s) under voltage v, and optionally the joint jerk q⃛
  // (rad/s³). Unlike outputs() this depends on v (the current's rate drives the torque's), so a
  // sampled plant evaluates it with the voltage it has been holding: the left derivative at a
  // ZOH switching instant. From (M + diag(Jm/r²)) q⃛ = (Km/r) di/dt - (Bm/r²) q̈ - h and
  // τ̇ = M q⃛ + h, with h = d/dt(M q̈ + C q̇ + G) at q⃛ = 0.
  Vector2 load_torque_rate(const State& s, const Vector2& v, Vector2* jerk = nullptr) const;

  // One RK4 step of length h with v held constant.
  void step(State& s, const Vector2& v, double h) const;
  void step(State& s, const Vector2& v) const { step(s, v, config_.step); }

  // One RK4 step from time t with the voltage re-evaluated at each stage:
  //   v = voltage(t_stage, stage_state, stage_outputs)   (a callable returning Eigen::Vector2d).
  // Allocation-free as long as the callable is.
  template <class VoltageFn>
  void step_closed_loop(State& s, double t, double h, VoltageFn&& voltage) const {
    Outputs o;
    State k1 = derivative(s, Vector2::Zero(), &o);  // outputs do not depend on v
    add_input(k1, voltage(t, s, o));
    const State s2 = axpy(s, 0.5 * h, k1);
    State k2 = derivative(s2, Vector2::Zero(), &o);
    add_input(k2, voltage(t + 0.5 * h, s2, o));
    const State s3 = axpy(s, 0.5 * h, k2);
    State k3 = derivative(s3, Vector2::Zero(), &o);
    add_input(k3, voltage(t + 0.5 * h, s3, o));
    const State s4 = axpy(s, h, k3);
    State k4 = derivative(s4, Vector2::Zero(), &o);
    add_input(k4, voltage(t + h, s4, o));
    combine(s, h, k1, k2, k3, k4);
  }

  // State with the given joint motion whose currents produce exactly the acceleration qdd, so
  // that x = (q, q̇, q̈) of each motor starts where a trajectory does (x(0) = x_d(0)).
  State consistent_state(const Vector2& q, const Vector2& qd, const Vector2& qdd) const;
  // The arm held still at q: currents that balance gravity (q̇ = q̈ = 0).
  State rest_state(const Vector2& q) const { return consistent_state(q, Vector2::Zero(), Vector2::Zero()); }
  // Per-joint third-order motor state (θ, θ̇, θ̈).
  Eigen::Vector3d motor_state(const State& s, const Outputs& o, int joint) const {
    return Eigen::Vector3d(s.q(joint), s.qd(joint), o.qdd(joint));
  }

 private:
  // The members above with the configuration's trigonometry evaluated once (same arithmetic).
  Outputs outputs(const dynamics::TwoLinkTerms& t, const State& s) const;
  // L di/dt = v - R i - (Kb/r) q̇.
  void current_rates(const State& s, const Vector2& v, State& ds) const {
    for (int j = 0; j < 2; ++j) ds.i(j) = (v(j) - resistance_(j) * s.i(j) - back_emf_(j) * s.qd(j)) / inductance_(j);
  }
  // derivative() for the RK4 stages: the state's rate only, no load torque.
  State stage_derivative(const State& s, const Vector2& v) const;

  void add_input(State& ds, const Vector2& v) const {
    ds.i(0) += v(0) / config_.motors[0].L;
    ds.i(1) += v(1) / config_.motors[1].L;
  }
  static State axpy(const State& s, double h, const State& ds) {
    State r;
    r.q = s.q + h * ds.q;
    r.qd = s.qd + h * ds.qd;
    r.i = s.i + h * ds.i;
    return r;
  }
  static void combine(State& s, double h, const State& k1, const State& k2, const State& k3,
                      const State& k4) {
    const double w = h / 6.0;
    s.q += w * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q);
    s.qd += w * (k1.qd + 2.0 * k2.qd + 2.0 * k3.qd + k4.qd);
    s.i += w * (k1.i + 2.0 * k2.i + 2.0 * k3.i + k4.i);
  }

  TwoLinkPlantConfig config_;
  dynamics::TwoLinkArm arm_;
  std::array<motor::ThirdOrderMotor, 2> motors_;
  Vector2 rotor_inertia_;  // Jm / r², kg·m²
  Vector2 rotor_damping_;  // Bm / r², N·m·s/rad
  Vector2 torque_constant_;  // Km / r, N·m/A
  Vector2 back_emf_;         // Kb / r, V·s/rad
  Vector2 resistance_;       // R, Ω
  Vector2 inductance_;       // L, H
};

}  // namespace servoflow::plants
