#include "counterswarm/control/mixer.h"

#include <gtest/gtest.h>

#include "counterswarm/physics/airframe.h"
#include "counterswarm/physics/motor.h"

namespace counterswarm::control {
namespace {

TEST(Mixer, EachAxisDrivesTheRightRotors) {
  const MixerMatrix m = MakeMixer(physics::GenericQuad());
  // Roll + (right side down): left rotors 1 (RL), 2 (FL) up; 0 (FR), 3 (RR) down.
  physics::MotorCommand c = Mix(m, 0.5, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_NEAR(c.u[0], 0.4, 1e-12);
  EXPECT_NEAR(c.u[1], 0.6, 1e-12);
  EXPECT_NEAR(c.u[2], 0.6, 1e-12);
  EXPECT_NEAR(c.u[3], 0.4, 1e-12);
  // Pitch + (nose down): rear rotors 1, 3 up.
  c = Mix(m, 0.5, Eigen::Vector3d(0, 0.1, 0));
  EXPECT_NEAR(c.u[0], 0.4, 1e-12);
  EXPECT_NEAR(c.u[1], 0.6, 1e-12);
  EXPECT_NEAR(c.u[2], 0.4, 1e-12);
  EXPECT_NEAR(c.u[3], 0.6, 1e-12);
  // Yaw + (CCW): CW rotors 2, 3 up.
  c = Mix(m, 0.5, Eigen::Vector3d(0, 0, 0.1));
  EXPECT_NEAR(c.u[0], 0.4, 1e-12);
  EXPECT_NEAR(c.u[1], 0.4, 1e-12);
  EXPECT_NEAR(c.u[2], 0.6, 1e-12);
  EXPECT_NEAR(c.u[3], 0.6, 1e-12);
}

TEST(Mixer, MixedTorqueHasTheCommandedSignInPhysics) {
  const physics::QuadrotorParams p = physics::GenericQuad();
  const MixerMatrix m = MakeMixer(p);
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d cmd = Eigen::Vector3d::Zero();
    cmd[axis] = 0.05;
    const physics::MotorCommand c = Mix(m, 0.5, cmd);
    Eigen::Vector3d F, tau;
    physics::RotorWrench(p, c.u, &F, &tau);
    EXPECT_GT(tau[axis], 0) << axis;
    for (int other = 0; other < 3; ++other) {
      if (other != axis) {
        EXPECT_NEAR(tau[other], 0, 1e-12) << axis << " " << other;
      }
    }
    EXPECT_NEAR(F.z(), 4 * 0.5 * p.rotors[0].max_thrust_n, 1e-9);  // collective unchanged
  }
}

TEST(Mixer, SaturationKeepsTheTorqueDifferential) {
  const MixerMatrix m = MakeMixer(physics::GenericQuad());
  // Near full throttle a roll command shifts the throttle down instead of clipping.
  physics::MotorCommand c = Mix(m, 0.98, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_NEAR(c.u[1] - c.u[0], 0.2, 1e-12);
  EXPECT_NEAR(c.u[1], 1.0, 1e-12);
  // A spread wider than [0, 1] is scaled down, keeping its direction.
  c = Mix(m, 0.5, Eigen::Vector3d(0.8, 0, 0));
  EXPECT_NEAR(c.u[1], 1.0, 1e-12);
  EXPECT_NEAR(c.u[0], 0.0, 1e-12);
  for (double u : c.u) {
    EXPECT_GE(u, 0.0);
    EXPECT_LE(u, 1.0);
  }
}

}  // namespace
}  // namespace counterswarm::control
