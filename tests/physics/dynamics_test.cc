#include "counterswarm/physics/dynamics.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "counterswarm/math/rotations.h"
#include "counterswarm/physics/aero.h"
#include "counterswarm/physics/airframe.h"
#include "counterswarm/physics/motor.h"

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
  EXPECT_NEAR(HoverSignal(p), 0.587, 0.001);  // sea level
  Scene scene;  // with ground far below
  PhysicsParams phys;
  const double ratio = phys.DensityRatioAt(10);  // thrust scales with the air density there
  const double u = HoverSignal(p, ratio);
  EXPECT_NEAR(u, HoverSignal(p) / 0.99904, 1e-5);
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0.3, ratio);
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
      const double ratio = phys.DensityRatioAt(10);
      QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 10), 0, ratio);
      Fly(p, Scene{}, phys, All(HoverSignal(p, ratio)), 10.0, &s);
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

// Cross-check (docs/physics.md): AirSim's faces give A_z = b_x b_y + 4 pi D^2 = 0.6765 m², so
// a level generic quad falls at sqrt(2 m g / (rho Cd A_z)) = 8.535 m/s at sea level (the
// old 4 pi (D/2)^2 area fell at 16.37 m/s).
TEST(Dynamics, FallWithDragApproachesAirSimTerminalVelocity) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  phys.air_density_altitude = false;  // sea-level air all the way down
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 1000), 0);
  s.motor = {0, 0, 0, 0};
  const double vt = TerminalSpeed(p);
  const double D = 0.2286;
  const double A_z = 0.18 * 0.11 + 4 * M_PI * D * D;  // MultiRotorPhysicsBody::createDragVertices
  EXPECT_NEAR(vt, std::sqrt(2 * 1.0 * 9.81 / (1.225 * 0.325 * A_z)), 1e-9);
  EXPECT_NEAR(vt, 8.535, 0.001);
  Fly(p, OpenSky(), phys, All(0), 0.5, &s);
  EXPECT_LT(-s.v_WB.z(), 0.9 * vt);  // still accelerating after 0.5 s
  Fly(p, OpenSky(), phys, All(0), 9.5, &s);
  EXPECT_NEAR(-s.v_WB.z(), vt, 1e-3 * vt);
  EXPECT_EQ(s.w_WB_B, Eigen::Vector3d::Zero());  // AirSim's faces give no torque
}

// With density scaling on (default), a body falling from 3000 m sees thinner air: its
// terminal speed there is vt(sea level) / sqrt(rho(h) / rho(0)).
TEST(Dynamics, TerminalSpeedFollowsAirDensity) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  phys.origin_altitude_m = 3000;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 0), 0);
  s.motor = {0, 0, 0, 0};
  Fly(p, OpenSky(), phys, All(0), 6.0, &s);
  const double ratio = phys.DensityRatioAt(s.p_WB.z());
  EXPECT_LT(ratio, 0.76);
  EXPECT_NEAR(-s.v_WB.z(), TerminalSpeed(p) / std::sqrt(ratio), 2e-3 * TerminalSpeed(p));
}

// Thrust and reaction torque scale with rho(h) / rho(0) (AirSim RotorActuator): at 1000 m the
// sea-level hover signal lifts only 0.9075 of the weight; with scaling off it hovers.
TEST(Dynamics, ThrustScalesWithAirDensityAtAltitude) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  const double ratio = phys.DensityRatioAt(1000);
  EXPECT_NEAR(ratio, 0.90748, 1e-4);
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 1000), 0);
  StepQuadrotor(p, OpenSky(), phys, All(HoverSignal(p)), &s, nullptr);
  EXPECT_NEAR(s.v_WB.z() / phys.substep_s, -p.gravity * (1 - ratio), 1e-3);
  s = HoveringState(p, Eigen::Vector3d(0, 0, 1000), 0, ratio);
  Fly(p, OpenSky(), phys, All(HoverSignal(p, ratio)), 2.0, &s);
  EXPECT_NEAR(s.p_WB.z(), 1000, 1e-3);
  phys.air_density_altitude = false;
  s = HoveringState(p, Eigen::Vector3d(0, 0, 1000), 0);
  Fly(p, OpenSky(), phys, All(HoverSignal(p)), 2.0, &s);
  EXPECT_NEAR(s.p_WB.z(), 1000, 1e-3);
}

// AirSim's RotorActuator takes the reaction torque from the unfiltered control signal
// (control_signal_input) and the thrust from the filtered one. A yaw step from hover so
// acts at once; with reaction_torque = "motor" it builds up with the motor lag.
TEST(Dynamics, ReactionTorqueFollowsTheUnfilteredCommand) {
  QuadrotorParams p = GenericQuad();
  ASSERT_TRUE(p.torque_from_command);
  PhysicsParams phys;
  const double u = HoverSignal(p), d = 0.05;
  const MotorCommand yaw{{u - d, u - d, u + d, u + d}};
  auto first_step_yaw_accel = [&](const QuadrotorParams& q) {
    QuadrotorState s = HoveringState(q, Eigen::Vector3d(0, 0, 10), 0);
    StepQuadrotor(q, OpenSky(), phys, yaw, &s, nullptr);
    return s.w_WB_B.z() / phys.substep_s;
  };
  const double izz = p.I_B(2, 2), q_max = p.rotors[0].max_torque_nm;
  const double ratio = phys.DensityRatioAt(10);
  EXPECT_NEAR(first_step_yaw_accel(p), 4 * d * q_max * ratio / izz, 1e-6);
  p.torque_from_command = false;
  const double alpha = MotorLagAlpha(p.motor_tau_s, phys.substep_s);
  EXPECT_NEAR(first_step_yaw_accel(p), 4 * d * alpha * q_max * ratio / izz, 1e-6);
}

// Cross-check (docs/physics.md): top speed in level flight. Flown at a fixed tilt with equal
// motors, AirSim's faces give no torque, so the attitude stays; from rest the drone
// converges to the level-flight speed where full thrust just holds altitude: 23.10 m/s at
// 18.75° tilt for the generic quad (the old areas allowed 55.2 m/s).
TEST(Dynamics, ConstantTiltConvergesToAirSimLevelFlightSpeed) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  phys.air_density_altitude = false;
  // The tilt at which level flight needs full thrust (bisection on the closed form).
  const double t_all = 4 * p.rotors[0].max_thrust_n;
  auto thrust_at = [&](double tilt) {
    const double v = LevelFlightSpeedAtTilt(p, tilt);
    const double c = std::cos(tilt), sn = std::sin(tilt);
    Eigen::Vector3d F, tau;
    DragWrench(p, p.air_density, Eigen::Vector3d(c * v, 0, sn * v), Eigen::Vector3d::Zero(), &F, &tau);
    return (p.mass_kg * p.gravity - (-F.x() * sn + F.z() * c)) / c;
  };
  double lo = 0.05, hi = 0.5;
  for (int i = 0; i < 60; ++i) (thrust_at(0.5 * (lo + hi)) < t_all ? lo : hi) = 0.5 * (lo + hi);
  const double tilt = 0.5 * (lo + hi), v_top = LevelFlightSpeedAtTilt(p, tilt);
  EXPECT_NEAR(tilt * 180 / M_PI, 18.75, 0.05);
  EXPECT_NEAR(v_top, 23.10, 0.02);

  const double tilt_test = 0.25;  // below the thrust limit: a reachable equilibrium
  const double v_eq = LevelFlightSpeedAtTilt(p, tilt_test), u = thrust_at(tilt_test) / t_all;
  ASSERT_LT(u, 1.0);
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 100), 0);
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(tilt_test, Eigen::Vector3d::UnitY()));
  s.motor = {u, u, u, u};
  Fly(p, OpenSky(), phys, All(u), 30.0, &s);
  EXPECT_NEAR(s.v_WB.x(), v_eq, 2e-3 * v_eq);
  EXPECT_NEAR(s.v_WB.z(), 0.0, 2e-3 * v_eq);
  EXPECT_NEAR(Eigen::AngleAxisd(s.q_WB).angle(), tilt_test, 1e-9);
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
  Fly(p, Scene{}, phys, All(HoverSignal(p, phys.DensityRatioAt(10))), 20.0, &s);
  // Small frontal area (AirSim's 0.0331 m²): a drift toward the wind speed.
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
  EXPECT_THROW(config::FromString<PhysicsParams>("origin_altitude_m = 20000\n"), Error);
  EXPECT_THROW(config::FromString<PhysicsParams>("air_density_altitude = 1\n"), Error);
  // Absurd wind is refused, not flown (1e6 m/s moved a drone 100 m per tick): each entry
  // within +-50 m/s.
  EXPECT_THROW(config::FromString<PhysicsParams>("wind_mps = [1e6, 0, 0]\n"), Error);
  EXPECT_THROW(config::FromString<PhysicsParams>("wind_mps = [0, 0, -50.5]\n"), Error);
  EXPECT_NO_THROW(config::FromString<PhysicsParams>("wind_mps = [50, -50, 0]\n"));
  const auto airsim = config::FromString<PhysicsParams>("origin_altitude_m = 122\nair_density_altitude = true\n");
  EXPECT_NEAR(airsim.DensityRatioAt(0), 0.98834, 1e-5);
  const std::string text = config::ToTomlString(PhysicsParams{});
  EXPECT_NE(text.find("semi_implicit_euler"), std::string::npos);
}

}  // namespace
}  // namespace counterswarm::physics
