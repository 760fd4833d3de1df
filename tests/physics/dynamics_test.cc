#include "counterswarm/physics/dynamics.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "counterswarm/math/rotations.h"
#include "counterswarm/physics/aero.h"
#include "counterswarm/physics/airframe.h"

namespace counterswarm::physics {
namespace {

Scene OpenSky() {
  Scene s;
  s.has_ground = false;
  s.bounds_min_W = s.bounds_max_W = Eigen::Vector3d::Zero();  // unbounded
  return s;
}

MotorCommand All(double u) { return MotorCommand{{u, u, u, u}}; }

void Fly(const QuadrotorParams& p, const Scene& scene, const PhysicsParams& phys,
         const MotorCommand& cmd, double seconds, QuadrotorState* s) {
  const int n = static_cast<int>(std::lround(seconds / phys.substep_s));
  for (int i = 0; i < n; ++i) StepQuadrotor(p, scene, phys, cmd, s, nullptr);
}

TEST(Dynamics, HoverHoldsAltitudeWithin1cmFor10s) {
  const QuadrotorParams p = GenericQuad();
  const double u = HoverSignal(p);
  EXPECT_NEAR(u, 0.587, 0.001);
  Scene scene;  // with ground far below
  PhysicsParams phys;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0.3);
  double max_dev = 0;
  for (int i = 0; i < 5000; ++i) {
    StepQuadrotor(p, scene, phys, All(u), &s, nullptr);
    max_dev = std::max(max_dev, std::abs(s.p_WB.z() - 10.0));
  }
  EXPECT_NEAR(s.time_s, 10.0, 1e-9);
  EXPECT_LT(max_dev, 0.01);
  EXPECT_LT((s.p_WB.head<2>()).norm(), 1e-6);
  EXPECT_FALSE(s.invalid);
  EXPECT_FALSE(s.landed);
}

TEST(Dynamics, HoverHoldsForBothThrustModelsAndIntegrators) {
  for (ThrustModel model : {ThrustModel::kLinear, ThrustModel::kQuadratic}) {
    for (Integrator integ : {Integrator::kSemiImplicitEuler, Integrator::kRk4}) {
      QuadrotorParams p = GenericQuad();
      p.thrust_model = model;
      PhysicsParams phys;
      phys.integrator = integ;
      QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0);
      Fly(p, Scene{}, phys, All(HoverSignal(p)), 10.0, &s);
      EXPECT_NEAR(s.p_WB.z(), 10.0, 0.01) << IntegratorName(integ);
      EXPECT_LT(s.v_WB.norm(), 1e-3);
    }
  }
}

TEST(Dynamics, FreeFallWithoutDragMatchesHalfGtSquared) {
  const QuadrotorParams p = GenericQuad();
  for (Integrator integ : {Integrator::kSemiImplicitEuler, Integrator::kRk4}) {
    PhysicsParams phys;
    phys.drag = false;
    phys.integrator = integ;
    QuadrotorState s = HoveringState(p, Eigen::Vector3d(1, 2, 100), 0);
    s.motor = {0, 0, 0, 0};
    Fly(p, OpenSky(), phys, All(0), 2.0, &s);
    const double t = s.time_s;
    EXPECT_NEAR(t, 2.0, 1e-9);
    EXPECT_NEAR(s.p_WB.z(), 100 - 0.5 * p.gravity * t * t, 1e-9) << IntegratorName(integ);
    EXPECT_NEAR(s.v_WB.z(), -p.gravity * t, 1e-9);
    EXPECT_NEAR(s.p_WB.x(), 1.0, 1e-12);
  }
}

TEST(Dynamics, FallWithDragApproachesTerminalVelocity) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 1000), 0);
  s.motor = {0, 0, 0, 0};
  const double vt = TerminalSpeed(p);
  EXPECT_NEAR(vt, std::sqrt(2 * 9.81 / (1.225 * 0.325 * p.drag_area_B.z())), 1e-9);
  Fly(p, OpenSky(), phys, All(0), 1.0, &s);
  EXPECT_LT(-s.v_WB.z(), 0.9 * vt);  // still accelerating after 1 s
  Fly(p, OpenSky(), phys, All(0), 14.0, &s);
  EXPECT_NEAR(-s.v_WB.z(), vt, 1e-3 * vt);
}

TEST(Dynamics, TorqueFreeSpinConservesMomentumAndEnergy) {
  QuadrotorParams p = GenericQuad();
  p.gravity = 0;
  for (Integrator integ : {Integrator::kSemiImplicitEuler, Integrator::kRk4}) {
    PhysicsParams phys;
    phys.drag = false;
    phys.integrator = integ;
    QuadrotorState s = HoveringState(p, Eigen::Vector3d::Zero(), 0);
    s.motor = {0, 0, 0, 0};
    s.w_WB_B = Eigen::Vector3d(1.0, 0.5, 3.0);  // intermediate-axis content: a tumbling spin
    const Eigen::Vector3d L0 = s.q_WB * (p.I_B * s.w_WB_B);
    const double E0 = 0.5 * s.w_WB_B.dot(p.I_B * s.w_WB_B);
    Fly(p, OpenSky(), phys, All(0), 10.0, &s);
    const Eigen::Vector3d L = s.q_WB * (p.I_B * s.w_WB_B);
    const double E = 0.5 * s.w_WB_B.dot(p.I_B * s.w_WB_B);
    const double tol_L = integ == Integrator::kRk4 ? 1e-8 : 1e-12;
    const double tol_E = integ == Integrator::kRk4 ? 1e-8 : 1e-5;
    EXPECT_LT((L - L0).norm() / L0.norm(), tol_L) << IntegratorName(integ);
    EXPECT_LT(std::abs(E - E0) / E0, tol_E) << IntegratorName(integ);
    EXPECT_NEAR(s.q_WB.norm(), 1.0, 1e-12);
  }
}

TEST(Dynamics, YawTorqueCommandSpinsBodyCounterClockwise) {
  // Rotors 2, 3 spin CW; speeding them up (same total thrust) yaws the body left (+z).
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  const double u = HoverSignal(p);
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0);
  Fly(p, Scene{}, phys, MotorCommand{{u - 0.05, u - 0.05, u + 0.05, u + 0.05}}, 0.5, &s);
  EXPECT_GT(s.w_WB_B.z(), 0.1);
  EXPECT_GT(math::YawOf(s.q_WB), 0.02);
  EXPECT_NEAR(s.w_WB_B.x(), 0.0, 1e-9);
  EXPECT_NEAR(s.w_WB_B.y(), 0.0, 1e-9);
}

TEST(Dynamics, RollAndPitchTorqueDirections) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  const double u = HoverSignal(p), d = 0.02;
  // Left rotors (1 RL, 2 FL) up: +x torque, positive roll (right side down).
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0);
  Fly(p, Scene{}, phys, MotorCommand{{u - d, u + d, u + d, u - d}}, 0.1, &s);
  EXPECT_GT(s.w_WB_B.x(), 0.1);
  EXPECT_GT(math::EulerFromQuat(s.q_WB).x(), 0.0);
  // Rear rotors (1 RL, 3 RR) up: +y torque, positive pitch (nose down).
  s = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0);
  Fly(p, Scene{}, phys, MotorCommand{{u - d, u + d, u - d, u + d}}, 0.1, &s);
  EXPECT_GT(s.w_WB_B.y(), 0.1);
  EXPECT_GT(math::EulerFromQuat(s.q_WB).y(), 0.0);
}

TEST(Dynamics, MotorLagDelaysThrust) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0);
  s.motor = {0, 0, 0, 0};
  StepQuadrotor(p, Scene{}, phys, All(1.0), &s, nullptr);
  EXPECT_NEAR(s.motor[0], 1.0 - std::exp(-phys.substep_s / p.motor_tau_s), 1e-12);
}

TEST(Dynamics, NonFiniteMotorCommandsNeverEnterTheState) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0);
  int bad = 0;
  for (int i = 0; i < 100; ++i) {
    bad += StepQuadrotor(p, Scene{}, phys, MotorCommand{{nan, inf, -inf, 7.0}}, &s, nullptr);
  }
  EXPECT_EQ(bad, 300);
  EXPECT_FALSE(s.invalid);
  EXPECT_TRUE(s.p_WB.allFinite() && s.v_WB.allFinite() && s.w_WB_B.allFinite());
  // NaN/inf -> 0 (off), 7 -> 1 (clamped): only rotor 3 runs.
  EXPECT_NEAR(s.motor[0], 0.0, 1e-6);
  EXPECT_NEAR(s.motor[3], 1.0, 1e-6);
}

TEST(Dynamics, BlowUpFreezesStateAndFlagsInvalid) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0);
  s.w_WB_B = Eigen::Vector3d(0, 0, 1e4);  // beyond max_rate_radps
  const QuadrotorState before = s;
  StepQuadrotor(p, Scene{}, phys, All(0.5), &s, nullptr);
  EXPECT_TRUE(s.invalid);
  EXPECT_EQ(s.p_WB, before.p_WB);
  EXPECT_EQ(s.time_s, before.time_s);
  // Invalid states are not stepped again.
  StepQuadrotor(p, Scene{}, phys, All(0.5), &s, nullptr);
  EXPECT_EQ(s.time_s, before.time_s);

  QuadrotorState n = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0);
  n.v_WB.x() = std::numeric_limits<double>::quiet_NaN();
  StepQuadrotor(p, Scene{}, phys, All(0.5), &n, nullptr);
  EXPECT_TRUE(n.invalid);
}

TEST(Dynamics, WindPushesTheBodyDownwind) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  phys.wind_W = Eigen::Vector3d(5, 0, 0);
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0);
  Fly(p, Scene{}, phys, All(HoverSignal(p)), 20.0, &s);
  // Small frontal area (0.0044 m²): a slow drift toward the wind speed.
  EXPECT_GT(s.v_WB.x(), 0.2);
  EXPECT_LT(s.v_WB.x(), 5.0);
  EXPECT_NEAR(s.v_WB.y(), 0.0, 1e-9);
}

TEST(Dynamics, SameInputsGiveIdenticalStateHash) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  auto rollout = [&](double perturb) {
    QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 20 + perturb), 0);
    for (int i = 0; i < 10000; ++i) {
      const double t = 0.002 * i;
      const double u = HoverSignal(p) + 0.01 * std::sin(3 * t);
      const double y = 0.002 * std::cos(2 * t);  // pure yaw torque
      StepQuadrotor(p, Scene{}, phys, MotorCommand{{u - y, u - y, u + y, u + y}}, &s, nullptr);
    }
    return StateHash(s);
  };
  const uint64_t a = rollout(0), b = rollout(0);
  EXPECT_NE(a, StateHash(HoveringState(p, Eigen::Vector3d(0, 0, 20), 0)));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, rollout(1e-9));
}

TEST(Dynamics, TickRunsSubstepsAndMergesEvents) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 0.03), 0);
  s.v_WB.z() = -1.0;
  ContactEvent e;
  StepQuadrotorTick(p, Scene{}, phys, All(0), &s, &e);
  EXPECT_NEAR(s.time_s, phys.tick_s(), 1e-12);
  EXPECT_EQ(e.kind, ContactEvent::Kind::kGroundTouch);
  EXPECT_GT(e.impact_speed_mps, 1.0);
}

TEST(Dynamics, PhysicsParamsConfig) {
  const auto ok = config::FromString<PhysicsParams>(
      "substep_s = 0.001\nsubsteps_per_tick = 20\nintegrator = \"rk4\"\nwind_mps = [1, 2, 0]\n");
  EXPECT_EQ(ok.integrator, Integrator::kRk4);
  EXPECT_EQ(ok.wind_W, Eigen::Vector3d(1, 2, 0));
  EXPECT_NEAR(ok.tick_s(), 0.02, 1e-15);
  EXPECT_THROW(config::FromString<PhysicsParams>("integrator = \"leapfrog\"\n"), Error);
  EXPECT_THROW(config::FromString<PhysicsParams>("substep_s = -1\n"), Error);
  EXPECT_THROW(config::FromString<PhysicsParams>("substeps = 3\n"), Error);
  const std::string text = config::ToTomlString(PhysicsParams{});
  EXPECT_NE(text.find("semi_implicit_euler"), std::string::npos);
}

}  // namespace
}  // namespace counterswarm::physics
