#include "counterswarm/control/attitude_controller.h"

#include <gtest/gtest.h>

#include "counterswarm/math/rotations.h"

namespace counterswarm::control {
namespace {

TEST(AttitudeController, SmallErrorsGiveProportionalRates) {
  AttitudeControllerParams p;
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  Eigen::Vector3d r = AttitudeControllerStep(p, 0.1, 0, 0, level);
  EXPECT_NEAR(r.x(), p.p.x() * 0.1, 1e-9);
  EXPECT_NEAR(r.y(), 0, 1e-12);
  r = AttitudeControllerStep(p, 0, -0.1, 0, level);
  EXPECT_NEAR(r.y(), -p.p.y() * 0.1, 1e-9);
  r = AttitudeControllerStep(p, 0, 0, 0.2, level);
  EXPECT_NEAR(r.z(), p.p.z() * 0.2, 1e-9);
}

TEST(AttitudeController, YawErrorTakesTheShortWayRound) {
  AttitudeControllerParams p;
  const Eigen::Quaterniond q = math::QuatFromYaw(-3.1);
  const Eigen::Vector3d r = AttitudeControllerStep(p, 0, 0, 3.1, q);
  // From -3.1 to 3.1 the short way is -0.083 rad (clockwise).
  EXPECT_LT(r.z(), 0);
  EXPECT_NEAR(r.z(), p.p.z() * (2 * math::kPi - 6.2) * -1, 1e-6);
}

TEST(AttitudeController, TiltIsCapped) {
  AttitudeControllerParams p;
  const Eigen::Vector3d capped = AttitudeControllerStep(p, 1.2, 0, 0, Eigen::Quaterniond::Identity());
  EXPECT_NEAR(capped.x(), p.p.x() * p.max_tilt_rad, 1e-9);
}

TEST(AttitudeController, ErrorIsInBodyFrame) {
  // Yawed 90°, a roll command is still a rotation about body x.
  AttitudeControllerParams p;
  const Eigen::Vector3d r = AttitudeControllerStep(p, 0.1, 0, 1.5707963, math::QuatFromYaw(1.5707963));
  EXPECT_NEAR(r.x(), p.p.x() * 0.1, 1e-6);
  EXPECT_NEAR(r.y(), 0, 1e-6);
}

TEST(AttitudeController, HeadingFormMatchesAngleForm) {
  AttitudeControllerParams p;
  const Eigen::Quaterniond q = math::QuatFromEuler(0.05, -0.1, 2.9);
  for (double yaw : {-3.0, -1.0, 0.0, 0.4, 2.5, 3.1}) {
    const Eigen::Vector3d a = AttitudeControllerStep(p, 0.2, 0.1, yaw, q);
    const Eigen::Vector3d b =
        AttitudeControllerStepHeading(p, 0.2, 0.1, Eigen::Vector2d(std::cos(yaw), std::sin(yaw)), q);
    EXPECT_NEAR((a - b).norm(), 0.0, 1e-9) << yaw;
  }
}

}  // namespace
}  // namespace counterswarm::control
