#include "counterswarm/control/cascade.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <limits>

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "counterswarm/math/rotations.h"
#include "counterswarm/physics/aero.h"
#include "counterswarm/physics/airframe.h"

namespace counterswarm::control {
namespace {

using physics::QuadrotorState;

// One drone flown by the cascade in a scene, 50 Hz ticks.
struct Sim {
  explicit Sim(const std::string& airframe = "generic_quad")
      : airframe(physics::LoadAirframeByName(airframe)) {}
  physics::QuadrotorParams airframe;
  CascadeParams params;
  CascadeState cascade;
  physics::PhysicsParams physics;
  physics::Scene scene;
  QuadrotorState x;
  physics::ContactEvent worst;

  void Tick(const Command& c) {
    physics::ContactEvent e;
    StepControlledTick(params, &cascade, c, airframe, scene, physics, &x, &e);
    physics::MergeEvent(e, &worst);
  }
  void Fly(const Command& c, double seconds) {
    for (int k = 0; k < std::lround(seconds / physics.tick_s()); ++k) Tick(c);
  }
  // Flies until CommandDone; returns the time it took (or -1 after `limit` seconds).
  double FlyUntilDone(const Command& c, double limit) {
    for (int k = 0; k < std::lround(limit / physics.tick_s()); ++k) {
      Tick(c);
      if (CommandDone(params, cascade, c, x)) return (k + 1) * physics.tick_s();
    }
    return -1;
  }
};

TEST(Cascade, HoverHoldsPositionAndHeading) {
  Sim s;
  s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(1, 2, 10), 0.5);
  double dev = 0;
  for (int k = 0; k < 500; ++k) {
    s.Tick(Command::Hover());
    dev = std::max(dev, (s.x.p_WB - Eigen::Vector3d(1, 2, 10)).norm());
  }
  EXPECT_LT(dev, 0.01);
  EXPECT_NEAR(math::YawOf(s.x.q_WB), 0.5, 1e-3);
  EXPECT_FALSE(CommandDone(s.params, s.cascade, Command::Hover(), s.x));
}

// Documented in docs/control.md: 5 m/s step from hover, default gains, generic quad:
// overshoot < 5 %, inside ±5 % of the target after < 2 s, altitude within 5 cm, and the
// drag-limited steady state of the P-only xy loop.
TEST(Cascade, VelocityStepSettlesWithinDocumentedTimeAndOvershoot) {
  Sim s;
  s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 10), 0);
  const Command c = Command::Velocity(Eigen::Vector3d(5, 0, 0));
  double vmax = 0, settle = 0, zdev = 0;
  for (int k = 0; k < 250; ++k) {
    s.Tick(c);
    const double t = (k + 1) * s.physics.tick_s(), v = s.x.v_WB.x();
    vmax = std::max(vmax, v);
    if (std::abs(v - 5.0) > 0.25) settle = t;
    zdev = std::max(zdev, std::abs(s.x.p_WB.z() - 10));
  }
  EXPECT_LT(vmax, 5.0 * 1.05);
  EXPECT_LT(settle, 2.0);
  EXPECT_GT(settle, 0.5);  // it is a real step, not a teleport
  EXPECT_LT(zdev, 0.05);
  // The velocity loop is P-only in xy (xy_i = 0, AirSim's), so it settles where its tilt
  // xy_p (5 - v) just balances the drag at v: with AirSim's drag areas 4.92 m/s (1.6 %
  // short; the old, 7.5x smaller frontal area left 0.2 %).
  const double xy_p = s.params.velocity.xy_p, rho = s.airframe.air_density * s.physics.DensityRatioAt(10);
  double lo = 4.0, hi = 5.0;
  for (int i = 0; i < 60; ++i) {
    const double v = 0.5 * (lo + hi);
    (physics::LevelFlightSpeedAtTilt(s.airframe, xy_p * (5.0 - v), rho) > v ? lo : hi) = v;
  }
  EXPECT_NEAR(lo, 4.92, 0.01);
  EXPECT_NEAR(s.x.v_WB.x(), lo, 0.01);
  EXPECT_NEAR(s.x.v_WB.y(), 0.0, 0.01);
}

// Cross-check (docs/physics.md): the 5 m/s step cannot beat physics. The fastest possible
// rise to 4.5 m/s is at full tilt (attitude.max_tilt_rad) from the first instant, altitude
// held, against AirSim's face drag (the 1-D force balance of LevelFlightSpeedAtTilt,
// integrated here): 0.719 s for the generic quad. The cascade, which must first tilt and
// then level out, takes longer (docs/physics.md lists both).
TEST(Cascade, VelocityStepIsSlowerThanTheDragLimitedBound) {
  Sim s;
  s.physics.air_density_altitude = false;  // the bound is for sea-level air
  const physics::QuadrotorParams& p = s.airframe;
  const double tilt = s.params.attitude.max_tilt_rad, c = std::cos(tilt), sn = std::sin(tilt);
  auto accel = [&](double v) {
    Eigen::Vector3d F, tau;
    physics::DragWrench(p, p.air_density, Eigen::Vector3d(c * v, 0, sn * v), Eigen::Vector3d::Zero(), &F, &tau);
    const double thrust = (p.mass_kg * p.gravity - (-F.x() * sn + F.z() * c)) / c;
    EXPECT_LT(thrust, 4 * p.rotors[0].max_thrust_n);  // altitude can be held all the way
    return (thrust * sn + F.x() * c + F.z() * sn) / p.mass_kg;
  };
  double v = 0, t_min = 0;
  const double dt = 1e-4;
  while (v < 4.5) {
    const double k1 = accel(v), k2 = accel(v + 0.5 * dt * k1), k3 = accel(v + 0.5 * dt * k2),
                 k4 = accel(v + dt * k3);
    v += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t_min += dt;
  }
  EXPECT_NEAR(t_min, 0.719, 0.002);

  s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 10), 0);
  const Command cmd = Command::Velocity(Eigen::Vector3d(5, 0, 0));
  double t_rise = -1;
  for (int k = 0; k < 250 && t_rise < 0; ++k) {
    s.Tick(cmd);
    if (s.x.v_WB.x() >= 4.5) t_rise = (k + 1) * s.physics.tick_s();
  }
  ASSERT_GT(t_rise, 0);
  EXPECT_GT(t_rise, t_min);
  EXPECT_LT(t_rise, 1.5);
  RecordProperty("t_rise_4_5_mps", std::to_string(t_rise));
  RecordProperty("t_min_4_5_mps", std::to_string(t_min));
  std::printf("5 m/s step: cascade reaches 4.5 m/s after %.3f s; drag-limited bound %.3f s\n", t_rise, t_min);
}

TEST(Cascade, MoveToPositionReachesGoalAndStops) {
  Sim s;
  s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 10), 0);
  const Eigen::Vector3d goal(20, 10, 15);
  const Command c = Command::MoveTo(goal, 4.0);
  double vmax = 0;
  double done = -1;
  for (int k = 0; k < 1500 && done < 0; ++k) {
    s.Tick(c);
    vmax = std::max(vmax, s.x.v_WB.norm());
    if (CommandDone(s.params, s.cascade, c, s.x)) done = k * 0.02;
  }
  ASSERT_GT(done, 0);
  EXPECT_LT((s.x.p_WB - goal).norm(), 0.2);
  EXPECT_LT(vmax, 4.0 * 1.1);  // speed limit respected (within the velocity loop's overshoot)
  s.Fly(c, 3.0);               // and it stays there
  EXPECT_LT((s.x.p_WB - goal).norm(), 0.05);
  EXPECT_LT(s.x.v_WB.norm(), 0.05);
}

TEST(Cascade, HeadlessKeepsHeadingWhileTranslating) {
  Sim s;
  s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 10), 0.7);
  const Command c = Command::VelocityHeadless(Eigen::Vector3d(0, 3, 0), 0.7);
  double yaw_dev = 0;
  for (int k = 0; k < 250; ++k) {
    s.Tick(c);
    yaw_dev = std::max(yaw_dev, std::abs(math::WrapAngle(math::YawOf(s.x.q_WB) - 0.7)));
  }
  EXPECT_LT(yaw_dev, 0.05);
  EXPECT_NEAR(s.x.v_WB.y(), 3.0, 0.05);  // travels north while facing 40° off east
  EXPECT_NEAR(s.x.v_WB.x(), 0.0, 0.05);
}

// A headless velocity does not depend on the heading while the drone turns to a new yaw
// set-point (the dogfight turns every tick): before the tilt was taken in the set-point's
// heading frame, flying +x at 5 m/s while the set-point jumped 1 rad ahead gave (1.2, 4.4)
// m/s after a second (found by the dogfight pilot's tests).
TEST(Cascade, HeadlessVelocityHoldsItsDirectionWhileTheHeadingTurns) {
  for (double yaw : {0.3, 1.0, 2.5, -1.5}) {
    Sim s;
    s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 20), 0.0);
    double worst_cross = 0;
    for (int k = 0; k < 150; ++k) {
      // The set-point keeps moving, as the dogfight's yaw actions move it.
      const double sp = yaw * std::min(1.0, (k + 1) / 25.0);
      s.Tick(Command::VelocityHeadless(Eigen::Vector3d(5, 0, 0), sp));
      worst_cross = std::max(worst_cross, std::abs(s.x.v_WB.y()));
    }
    EXPECT_LT(worst_cross, 0.35) << "yaw " << yaw;
    std::printf("yaw set-point %+.1f rad: largest cross-track speed %.3f m/s\n", yaw, worst_cross);
    EXPECT_NEAR(s.x.v_WB.x(), 5.0, 0.4) << "yaw " << yaw;
    EXPECT_NEAR(math::WrapAngle(math::YawOf(s.x.q_WB) - yaw), 0.0, 0.05) << "yaw " << yaw;
  }
}

TEST(Cascade, VelocityWithYawRateTurns) {
  Sim s;
  s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 10), 0);
  s.Fly(Command::VelocityYawRate(Eigen::Vector3d(1, 0, 0), 0.5), 3.0);
  EXPECT_NEAR(s.x.w_WB_B.z(), 0.5, 0.02);
  EXPECT_GT(math::YawOf(s.x.q_WB), 1.2);
  EXPECT_NEAR(s.x.v_WB.x(), 1.0, 0.1);
}

TEST(Cascade, TakeoffHoverLand) {
  Sim s;
  s.x = physics::RestingState(s.airframe, s.scene, 2, 3, 0.3);
  // Landed and told to hover: motors idle, nothing moves.
  s.Fly(Command::Hover(), 1.0);
  EXPECT_TRUE(s.x.landed);
  EXPECT_EQ(s.x.motor[0], 0.0);
  const double t_up = s.FlyUntilDone(Command::Takeoff(), 15.0);
  ASSERT_GT(t_up, 0);
  EXPECT_LT(t_up, 6.0);
  EXPECT_NEAR(s.x.p_WB.z(), s.airframe.ground_clearance_m + s.params.takeoff_height_m, 0.1);
  EXPECT_NEAR(s.x.p_WB.x(), 2, 0.1);
  EXPECT_NEAR(math::YawOf(s.x.q_WB), 0.3, 0.02);
  s.worst = {};
  const double t_down = s.FlyUntilDone(Command::Land(), 20.0);
  ASSERT_GT(t_down, 0);
  EXPECT_TRUE(s.x.landed);
  EXPECT_FALSE(s.x.crashed);
  EXPECT_LE(s.worst.impact_speed_mps, s.params.land_speed_mps + 0.05);
  s.Fly(Command::Land(), 0.5);
  EXPECT_NEAR(s.x.motor[0], 0.0, 1e-3);  // motors off once landed
  EXPECT_DOUBLE_EQ(s.x.p_WB.z(), s.airframe.ground_clearance_m);
}

TEST(Cascade, AltitudeAndRotateToYaw) {
  Sim s;
  s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 10), 0);
  ASSERT_GT(s.FlyUntilDone(Command::Altitude(6.0), 15.0), 0);
  EXPECT_NEAR(s.x.p_WB.z(), 6.0, s.params.arrive_tolerance_m);
  EXPECT_LT(s.x.p_WB.head<2>().norm(), 0.05);
  // Rotate-to-yaw holds the position where the altitude command ended (within the arrive
  // tolerance of 6 m; with AirSim's larger z drag area the descent ends nearer its edge).
  const Eigen::Vector3d held = s.x.p_WB;
  const double t = s.FlyUntilDone(Command::RotateToYaw(-2.0), 10.0);
  ASSERT_GT(t, 0);
  EXPECT_NEAR(math::YawOf(s.x.q_WB), -2.0, 0.035);
  EXPECT_LT((s.x.p_WB - held).norm(), 0.05) << s.x.p_WB.transpose() << " vs " << held.transpose();
}

TEST(Cascade, AttitudeAndRateModes) {
  Sim s;
  s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 50), 0);
  const double hover = physics::HoverSignal(s.airframe);
  s.Fly(Command::Attitude(0.2, -0.1, 0.3, hover / (std::cos(0.2) * std::cos(0.1))), 2.0);
  const Eigen::Vector3d e = math::EulerFromQuat(s.x.q_WB);
  EXPECT_NEAR(e.x(), 0.2, 0.01);
  EXPECT_NEAR(e.y(), -0.1, 0.01);
  EXPECT_NEAR(e.z(), 0.3, 0.01);
  EXPECT_LT(s.x.v_WB.y(), -0.5);  // rolled right: drifting right (south at yaw ~0)
  s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 50), 0);
  s.Fly(Command::Rates(0, 0, 1.0, hover), 1.0);
  EXPECT_NEAR(s.x.w_WB_B.z(), 1.0, 0.05);
}

TEST(Cascade, MotorModePassesThroughClamped) {
  Sim s;
  s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 10), 0);
  const physics::MotorCommand m =
      CascadeStep(s.params, &s.cascade, Command::Motors(0.1, 0.2, 1.3, -1), s.x, s.airframe, 0.002);
  EXPECT_EQ(m.u[0], 0.1);
  EXPECT_EQ(m.u[1], 0.2);
  EXPECT_EQ(m.u[2], 1.0);
  EXPECT_EQ(m.u[3], 0.0);
}

TEST(Cascade, NonFiniteCommandsAreRejectedAndNeverReachTheState) {
  Sim s;
  s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 10), 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Command bad[] = {Command::Velocity(Eigen::Vector3d(nan, 0, 0)), Command::MoveTo(Eigen::Vector3d(inf, 0, 0), 1),
                   Command::Attitude(0, nan, 0, 0.5), Command::Rates(0, 0, 0, inf),
                   Command::Motors(nan, 0.5, 0.5, 0.5), Command::Altitude(-inf),
                   Command::VelocityHeadless(Eigen::Vector3d::Zero(), nan)};
  for (const Command& c : bad) {
    EXPECT_THROW(ValidateCommand(c), Error);
    s.Fly(c, 0.2);
  }
  EXPECT_EQ(s.cascade.rejected_commands, 7u * 10u * 10u);
  EXPECT_FALSE(s.x.invalid);
  EXPECT_TRUE(s.x.p_WB.allFinite());
  EXPECT_LT((s.x.p_WB - Eigen::Vector3d(0, 0, 10)).norm(), 0.05);  // it hovered instead
  EXPECT_THROW(ValidateCommand(Command::Motors(0.5, 1.2, 0.5, 0.5)), Error);
  EXPECT_THROW(ValidateCommand(Command::Attitude(0, 0, 0, -0.1)), Error);
  EXPECT_THROW(ValidateCommand(Command::MoveTo(Eigen::Vector3d::Zero(), -1)), Error);
  EXPECT_NO_THROW(ValidateCommand(Command::MoveTo(Eigen::Vector3d::Zero(), 3)));
}

TEST(Cascade, SeqReanchorsHover) {
  Sim s;
  const Eigen::Vector3d p0(0, 0, 10);
  s.x = physics::HoveringState(s.airframe, p0, 0);
  const Command h = Command::Hover();
  s.Fly(h, 1.0);
  s.x.p_WB.x() += 2.0;  // a disturbance: same command, so it flies back to its anchor
  s.Fly(h, 6.0);
  EXPECT_LT((s.x.p_WB - p0).norm(), 0.05);
  s.x.p_WB.x() += 2.0;
  Command h2 = Command::Hover();
  h2.seq = 1;  // a new hover command: anchored where it is now
  s.Fly(h2, 6.0);
  EXPECT_LT((s.x.p_WB - (p0 + Eigen::Vector3d(2, 0, 0))).norm(), 0.05);
}

TEST(Cascade, OtherAirframesFlyWithDefaultGains) {
  for (const char* name : {"crazyflie2", "racer"}) {
    Sim s(name);
    s.x = physics::HoveringState(s.airframe, Eigen::Vector3d(0, 0, 5), 0);
    const Command c = Command::MoveTo(Eigen::Vector3d(5, -3, 6), 3.0);
    EXPECT_GT(s.FlyUntilDone(c, 20.0), 0) << name;
    EXPECT_LT((s.x.p_WB - c.p_W).norm(), 0.2) << name;
  }
}

// Gains far outside their ranges are refused with the key and the value, not flown
// (issue 10 section 4: control.rate.p = [1e9, ...] was accepted).
TEST(Cascade, GainsOutOfRangeAreRefused) {
  auto error = [](const std::string& text) {
    try {
      config::FromString<CascadeParams>(text);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("[rate]\np = [1e9, 0.25, 0.25]\n").find("control.rate.p entries must be in [0, 10], got [1000000000, 0.25, 0.25]"),
            std::string::npos);
  EXPECT_NE(error("[rate]\nd = [0, 0, 11]\n").find("control.rate.d"), std::string::npos);
  EXPECT_NE(error("[attitude]\np = [5, 5, 1e3]\n").find("control.attitude.p entries must be in [0, 100]"),
            std::string::npos);
  EXPECT_NE(error("[velocity]\nz_i = 1e9\n").find("control.velocity.z_i must be in [0, 100], got 1000000000"),
            std::string::npos);
  EXPECT_NE(error("[position]\nxy_p = 101\n").find("control.position.xy_p must be in (0, 100]"),
            std::string::npos);
  EXPECT_EQ(error("[rate]\np = [10, 0, 0]\n[attitude]\np = [100, 0, 0]\n[velocity]\nz_p = 100\n"
                  "[position]\nz_p = 100\n"),
            "");
}

TEST(Cascade, ParamsConfigAndModeNames) {
  const auto p = config::FromString<CascadeParams>(
      "takeoff_height_m = 5\n[rate]\np = [0.3, 0.3, 0.2]\n[position]\nmax_speed_mps = 8\n");
  EXPECT_EQ(p.takeoff_height_m, 5);
  EXPECT_EQ(p.rate.p, Eigen::Vector3d(0.3, 0.3, 0.2));
  EXPECT_EQ(p.position.max_speed_mps, 8);
  EXPECT_THROW(config::FromString<CascadeParams>("[velocity]\nmin_throttle = 2\n"), Error);
  EXPECT_THROW(config::FromString<CascadeParams>("[attitude]\nmax_tilt = 0.3\n"), Error);
  EXPECT_THROW(config::FromString<CascadeParams>("land_speed_mps = 0\n"), Error);
  for (Mode m : {Mode::kMotors, Mode::kAttitudeThrottle, Mode::kRateThrottle, Mode::kVelocity,
                 Mode::kPosition, Mode::kAltitude, Mode::kYaw, Mode::kHover, Mode::kTakeoff, Mode::kLand}) {
    EXPECT_EQ(ParseMode(ModeName(m)), m);
  }
  EXPECT_THROW(ParseMode("loop"), Error);
}

}  // namespace
}  // namespace counterswarm::control
