#include "counterswarm/physics/motor.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "counterswarm/physics/airframe.h"

namespace counterswarm::physics {
namespace {

TEST(Motor, SanitizeReplacesNonFiniteAndClamps) {
  MotorCommand c;
  c.u = {std::numeric_limits<double>::quiet_NaN(), 1.5, -0.2,
         std::numeric_limits<double>::infinity()};
  EXPECT_EQ(SanitizeMotorCommand(&c), 2);
  EXPECT_EQ(c.u[0], 0.0);
  EXPECT_EQ(c.u[1], 1.0);
  EXPECT_EQ(c.u[2], 0.0);
  EXPECT_EQ(c.u[3], 0.0);
}

TEST(Motor, FirstOrderLagMatchesExponential) {
  const double tau = 0.005, dt = 0.002;
  QuadrotorState s;
  MotorCommand c;
  c.u = {1, 1, 1, 1};
  const double alpha = MotorLagAlpha(tau, dt);
  for (int k = 0; k < 5; ++k) UpdateMotors(c, alpha, &s);
  EXPECT_NEAR(s.motor[0], 1.0 - std::exp(-5 * dt / tau), 1e-12);
  EXPECT_EQ(MotorLagAlpha(0.0, dt), 1.0);
}

TEST(Motor, WrenchOfEqualMotorsIsPureThrust) {
  const QuadrotorParams p = GenericQuad();
  Eigen::Vector3d F, tau;
  RotorWrench(p, {0.5, 0.5, 0.5, 0.5}, &F, &tau);
  EXPECT_NEAR(F.z(), 2.0 * 4.179, 0.01);
  EXPECT_NEAR(tau.norm(), 0.0, 1e-12);
}

TEST(Motor, GenericRotorMaxima) {
  const QuadrotorParams p = GenericQuad();
  for (const Rotor& r : p.rotors) {
    EXPECT_NEAR(r.max_thrust_n, 4.179, 0.001);
    EXPECT_NEAR(r.max_torque_nm, 0.0556, 0.0001);
  }
}

TEST(Motor, YawTorqueDirection) {
  // Speeding up the CW rotors (2, 3) pushes the body CCW: +z torque.
  const QuadrotorParams p = GenericQuad();
  Eigen::Vector3d F, tau;
  RotorWrench(p, {0.4, 0.4, 0.6, 0.6}, &F, &tau);
  EXPECT_GT(tau.z(), 0.0);
  EXPECT_NEAR(tau.x(), 0.0, 1e-12);
  EXPECT_NEAR(tau.y(), 0.0, 1e-12);
  EXPECT_NEAR(tau.z(), 2 * 0.2 * p.rotors[0].max_torque_nm, 1e-9);
}

TEST(Motor, RpmFromSignal) {
  QuadrotorParams p = GenericQuad();
  EXPECT_NEAR(RotorRpm(p, 0, 1.0), 6396.667, 1e-6);
  EXPECT_NEAR(RotorRpm(p, 0, 0.25), 0.5 * 6396.667, 1e-6);  // thrust ∝ rpm²
  p.thrust_model = ThrustModel::kQuadratic;
  EXPECT_NEAR(RotorRpm(p, 0, 0.25), 0.25 * 6396.667, 1e-6);
}

}  // namespace
}  // namespace counterswarm::physics
