#include "counterswarm/control/rate_controller.h"

#include <gtest/gtest.h>

namespace counterswarm::control {
namespace {

TEST(RateController, ProportionalOnRateError) {
  RateControllerParams p;
  RateControllerState s;
  const Eigen::Vector3d out =
      RateControllerStep(p, &s, Eigen::Vector3d(1.0, -0.5, 0.2), Eigen::Vector3d(0.5, 0, 0), 0.002);
  EXPECT_NEAR(out.x(), 0.25 * 0.5, 1e-12);
  EXPECT_NEAR(out.y(), -0.25 * 0.5, 1e-12);
  EXPECT_NEAR(out.z(), 0.25 * 0.2, 1e-12);
}

TEST(RateController, CommandedRateAndOutputAreCapped) {
  RateControllerParams p;
  RateControllerState s;
  // 10 rad/s is capped to 2.5: output 0.25 * 2.5 = 0.625, then capped to max_output 0.5.
  Eigen::Vector3d out = RateControllerStep(p, &s, Eigen::Vector3d(10, 0, 0), Eigen::Vector3d::Zero(), 0.002);
  EXPECT_NEAR(out.x(), 0.5, 1e-12);
  p.max_output = 1.0;
  out = RateControllerStep(p, &s, Eigen::Vector3d(10, 0, 0), Eigen::Vector3d::Zero(), 0.002);
  EXPECT_NEAR(out.x(), 0.625, 1e-12);
}

TEST(RateController, IntegralAccumulatesAndIsBounded) {
  RateControllerParams p;
  p.p.setZero();
  p.i = Eigen::Vector3d(1.0, 1.0, 1.0);
  RateControllerState s;
  Eigen::Vector3d out;
  for (int k = 0; k < 10; ++k) out = RateControllerStep(p, &s, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), 0.01);
  EXPECT_NEAR(out.x(), 0.1, 1e-12);
  for (int k = 0; k < 1000; ++k) out = RateControllerStep(p, &s, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), 0.01);
  EXPECT_NEAR(out.x(), p.max_integral, 1e-12);
}

TEST(RateController, DerivativeOnMeasurementDamps) {
  RateControllerParams p;
  p.p.setZero();
  p.d = Eigen::Vector3d(0.004, 0, 0);
  RateControllerState s;
  RateControllerStep(p, &s, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01);
  const Eigen::Vector3d out = RateControllerStep(p, &s, Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), 0.01);
  EXPECT_NEAR(out.x(), -0.004 * 1.0 / 0.01, 1e-12);
}

TEST(RateController, ValidateRejectsBadGains) {
  RateControllerParams p;
  p.max_rate_radps = -1;
  EXPECT_THROW(p.Validate(), Error);
  p = RateControllerParams{};
  p.p.x() = std::nan("");
  EXPECT_THROW(p.Validate(), Error);
  EXPECT_NO_THROW(RateControllerParams{}.Validate());
}

}  // namespace
}  // namespace counterswarm::control
