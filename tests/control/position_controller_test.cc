#include "counterswarm/control/position_controller.h"

#include <gtest/gtest.h>

namespace counterswarm::control {
namespace {

TEST(PositionController, ProportionalThenCapped) {
  PositionControllerParams p;
  Eigen::Vector3d v = PositionControllerStep(p, Eigen::Vector3d(1, 0, 0.5), Eigen::Vector3d::Zero(), 0);
  EXPECT_NEAR(v.x(), p.xy_p * 1, 1e-12);
  EXPECT_NEAR(v.z(), p.z_p * 0.5, 1e-12);
  v = PositionControllerStep(p, Eigen::Vector3d(100, 0, 0), Eigen::Vector3d::Zero(), 0);
  EXPECT_NEAR(v.norm(), p.max_speed_mps, 1e-12);
  v = PositionControllerStep(p, Eigen::Vector3d(100, 100, 0), Eigen::Vector3d::Zero(), 2.0);
  EXPECT_NEAR(v.norm(), 2.0, 1e-12);
  EXPECT_NEAR(v.x(), v.y(), 1e-12);
  // A limit above the stage cap does not raise it.
  v = PositionControllerStep(p, Eigen::Vector3d(100, 0, 0), Eigen::Vector3d::Zero(), 50.0);
  EXPECT_NEAR(v.norm(), p.max_speed_mps, 1e-12);
}

}  // namespace
}  // namespace counterswarm::control
