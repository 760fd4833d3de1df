#include "counterswarm/math/rotations.h"

#include <gtest/gtest.h>

namespace counterswarm::math {
namespace {

TEST(Rotations, EulerRoundTrip) {
  for (double r : {-1.0, -0.3, 0.0, 0.7}) {
    for (double p : {-1.2, 0.0, 0.4}) {
      for (double y : {-3.0, -0.5, 0.0, 2.0}) {
        const Eigen::Vector3d e = EulerFromQuat(QuatFromEuler(r, p, y));
        EXPECT_NEAR(e.x(), r, 1e-12);
        EXPECT_NEAR(e.y(), p, 1e-12);
        EXPECT_NEAR(e.z(), y, 1e-12);
      }
    }
  }
}

TEST(Rotations, EulerMatchesZyxComposition) {
  const double r = 0.3, p = -0.2, y = 1.1;
  const Eigen::Quaterniond expected = Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(std::abs(QuatFromEuler(r, p, y).dot(expected)), 1.0, 1e-12);
}

TEST(Rotations, SignConventions) {
  // Positive pitch lowers the nose (body x gets a negative world z component).
  EXPECT_LT((QuatFromEuler(0, 0.3, 0) * Eigen::Vector3d::UnitX()).z(), 0);
  // Positive roll lowers the right side (body -y goes down).
  EXPECT_LT((QuatFromEuler(0.3, 0, 0) * -Eigen::Vector3d::UnitY()).z(), 0);
  // Positive yaw turns the nose left (toward +y).
  EXPECT_GT((QuatFromEuler(0, 0, 0.3) * Eigen::Vector3d::UnitX()).y(), 0);
}

TEST(Rotations, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5 + 4 * kPi), 0.5, 1e-12);
  EXPECT_NEAR(WrapAngle(-0.5 - 2 * kPi), -0.5, 1e-12);
}

TEST(Rotations, YawOfIgnoresTilt) {
  EXPECT_NEAR(YawOf(QuatFromEuler(0.2, -0.3, 1.3)), 1.3, 1e-12);
}

TEST(Rotations, IntegrateBodyRatesIsExactForConstantRate) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d w(0.0, 0.0, 2.0);
  for (int i = 0; i < 1000; ++i) q = IntegrateBodyRates(q, w, 0.001);
  EXPECT_NEAR(YawOf(q), 2.0, 1e-9);
  EXPECT_NEAR(q.norm(), 1.0, 1e-14);
}

TEST(Rotations, RotationErrorRecoversAxisAngle) {
  const Eigen::Quaterniond a = QuatFromEuler(0.1, 0.2, 0.3);
  const Eigen::Vector3d rv(0.3, -0.2, 0.5);
  const Eigen::Quaterniond b = a * Eigen::Quaterniond(Eigen::AngleAxisd(rv.norm(), rv.normalized()));
  const Eigen::Vector3d e = RotationError(a, b);
  EXPECT_NEAR((e - rv).norm(), 0.0, 1e-12);
  EXPECT_NEAR(RotationError(a, a).norm(), 0.0, 1e-15);
}

TEST(Rotations, FastSinCosMatchesLibm) {
  for (double x = -2.0; x <= 2.0; x += 0.01) {
    double s, c;
    SinCos(x, &s, &c);
    EXPECT_NEAR(s, std::sin(x), 1e-11) << x;
    EXPECT_NEAR(c, std::cos(x), 1e-11) << x;
  }
}

TEST(Rotations, HeadingOf) {
  const Eigen::Vector2d h = HeadingOf(QuatFromEuler(0.3, 0.2, 2.0));
  EXPECT_NEAR(h.x(), std::cos(2.0), 1e-12);
  EXPECT_NEAR(h.y(), std::sin(2.0), 1e-12);
}

TEST(Rotations, RotationErrorLargeAndSmallAnglesAgree) {
  for (double angle : {1e-6, 0.01, 0.3, 0.49, 0.51, 1.0, 3.0}) {
    const Eigen::Quaterniond b(Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()));
    EXPECT_NEAR(RotationError(Eigen::Quaterniond::Identity(), b).norm(), angle, 1e-10) << angle;
  }
}

}  // namespace
}  // namespace counterswarm::math
