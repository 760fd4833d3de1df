#include "counterswarm/baselines/intercept.h"

#include <cmath>

#include <gtest/gtest.h>

#include "counterswarm/common/rng.h"

namespace counterswarm::baselines {
namespace {

TEST(Intercept, HeadOnAtEqualSpeeds) {
  // Target 10 m away coming straight at the pursuer at 1 m/s: meet halfway at t = 5 s.
  const Intercept c = SolveIntercept(0, 0, 1.0, 10, 0, -1, 0);
  ASSERT_TRUE(c.feasible);
  EXPECT_NEAR(c.t_s, 5.0, 1e-12);
  EXPECT_NEAR(c.x, 5.0, 1e-12);
  EXPECT_NEAR(c.y, 0.0, 1e-12);
}

TEST(Intercept, StaticTargetIsDistanceOverSpeed) {
  const Intercept c = SolveIntercept(1, 1, 2.0, 4, 5, 0, 0);
  ASSERT_TRUE(c.feasible);
  EXPECT_NEAR(c.t_s, 2.5, 1e-12);
  EXPECT_NEAR(c.x, 4.0, 1e-12);
}

TEST(Intercept, CrossingTarget) {
  // Target at (0, 10) moving +x at 3 m/s, pursuer at the origin with 5 m/s: 3-4-5 triangle,
  // (3t)² + 10² = (5t)² → t = 2.5 s at (7.5, 10).
  const Intercept c = SolveIntercept(0, 0, 5.0, 0, 10, 3, 0);
  ASSERT_TRUE(c.feasible);
  EXPECT_NEAR(c.t_s, 2.5, 1e-12);
  EXPECT_NEAR(c.x, 7.5, 1e-12);
  EXPECT_NEAR(c.y, 10.0, 1e-12);
}

TEST(Intercept, FleeingTargetAtEqualOrHigherSpeedIsInfeasible) {
  EXPECT_FALSE(SolveIntercept(0, 0, 1.0, 5, 0, 1, 0).feasible);
  EXPECT_FALSE(SolveIntercept(0, 0, 1.0, 5, 0, 2, 0).feasible);
  // Faster target coming closer: feasible (earliest root).
  const Intercept c = SolveIntercept(0, 0, 1.0, 10, 0, -2, 0);
  ASSERT_TRUE(c.feasible);
  EXPECT_NEAR(c.t_s, 10.0 / 3.0, 1e-12);
}

TEST(Intercept, RandomCasesSatisfyTheEquation) {
  Rng rng(5);
  int feasible = 0;
  for (int k = 0; k < 1000; ++k) {
    const double px = rng.Uniform(-10, 10), py = rng.Uniform(-10, 10), s = rng.Uniform(0.5, 2);
    const double tx = rng.Uniform(-10, 10), ty = rng.Uniform(-10, 10);
    const double vx = rng.Uniform(-2, 2), vy = rng.Uniform(-2, 2);
    const Intercept c = SolveIntercept(px, py, s, tx, ty, vx, vy);
    if (!c.feasible) continue;
    ++feasible;
    EXPECT_GE(c.t_s, 0.0);
    EXPECT_NEAR(std::hypot(c.x - px, c.y - py), s * c.t_s, 1e-7);
    EXPECT_NEAR(c.x, tx + vx * c.t_s, 1e-9);
  }
  EXPECT_GT(feasible, 300);
}

}  // namespace
}  // namespace counterswarm::baselines
