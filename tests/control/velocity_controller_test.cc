#include "counterswarm/control/velocity_controller.h"

#include <gtest/gtest.h>

namespace counterswarm::control {
namespace {

constexpr double kHover = 0.587;
constexpr double kTilt = 0.5707;
const Eigen::Vector2d kEast(1, 0);  // heading yaw = 0

TEST(VelocityController, ForwardErrorPitchesNoseDownLeftErrorRollsNegative) {
  VelocityControllerParams p;
  VelocityControllerState s;
  TiltThrottle t = VelocityControllerStep(p, &s, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), kEast,
                                          kHover, kTilt, 0.002);
  EXPECT_NEAR(t.pitch_rad, 0.2, 1e-12);
  EXPECT_NEAR(t.roll_rad, 0.0, 1e-12);
  t = VelocityControllerStep(p, &s, Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero(), kEast, kHover, kTilt, 0.002);
  EXPECT_NEAR(t.roll_rad, -0.2, 1e-12);
  EXPECT_NEAR(t.pitch_rad, 0.0, 1e-12);
}

TEST(VelocityController, ErrorIsRotatedIntoTheHeadingFrame) {
  VelocityControllerParams p;
  VelocityControllerState s;
  // Facing north (yaw 90°), a northward error is "forward".
  const TiltThrottle t = VelocityControllerStep(p, &s, Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero(),
                                                Eigen::Vector2d(0, 1), kHover, kTilt, 0.002);
  EXPECT_NEAR(t.pitch_rad, 0.2, 1e-9);
  EXPECT_NEAR(t.roll_rad, 0.0, 1e-9);
}

TEST(VelocityController, TiltMagnitudeIsCapped) {
  VelocityControllerParams p;
  VelocityControllerState s;
  const TiltThrottle t = VelocityControllerStep(p, &s, Eigen::Vector3d(10, 10, 0), Eigen::Vector3d::Zero(), kEast,
                                                kHover, kTilt, 0.002);
  EXPECT_NEAR(std::hypot(t.roll_rad, t.pitch_rad), kTilt, 1e-12);
}

TEST(VelocityController, HoverFeedForwardAndVerticalPI) {
  VelocityControllerParams p;
  VelocityControllerState s;
  TiltThrottle t = VelocityControllerStep(p, &s, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kEast, kHover,
                                          kTilt, 0.002);
  EXPECT_NEAR(t.throttle, kHover, 1e-12);
  t = VelocityControllerStep(p, &s, Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d::Zero(), kEast, kHover, kTilt, 0.01);
  EXPECT_NEAR(t.throttle, kHover + 2.0 * 0.1 + 2.0 * 0.1 * 0.01, 1e-12);
  // Saturated throttle: the integral stops growing (no wind-up).
  s = VelocityControllerState{};
  for (int k = 0; k < 1000; ++k) {
    t = VelocityControllerStep(p, &s, Eigen::Vector3d(0, 0, 5), Eigen::Vector3d::Zero(), kEast, kHover, kTilt, 0.01);
  }
  EXPECT_DOUBLE_EQ(t.throttle, p.max_throttle);
  EXPECT_LT(s.integral_z, 0.05);
}

}  // namespace
}  // namespace counterswarm::control
