#include "counterswarm/env/formation/line_fit.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/rng.h"

namespace counterswarm::env::formation {
namespace {

LineSums SumsOf(const std::vector<Vec2>& p) {
  LineSums s;
  for (const auto& q : p) s.Add(q.x(), q.y());
  return s;
}

TEST(LineFit, FootOnExactLineBothFits) {
  // Points on y = 2x + 1; the foot of the origin is (-2/5, 1/5).
  std::vector<Vec2> p;
  for (int i = -3; i <= 4; ++i) p.emplace_back(0.7 * i, 2 * 0.7 * i + 1);
  for (FitKind k : {FitKind::kOls, FitKind::kTls}) {
    Vec2 foot;
    ASSERT_TRUE(FootFromOrigin(SumsOf(p), k, &foot));
    EXPECT_NEAR(foot.x(), -0.4, 1e-12);
    EXPECT_NEAR(foot.y(), 0.2, 1e-12);
  }
}

TEST(LineFit, OlsMinimisesVerticalTlsOrthogonal) {
  // (0,0), (1,1), (2,0): OLS is y = 1/3 (slope 0) -> foot (0, 1/3). TLS: scatter
  // [[2, 0], [0, 2/3]] -> principal axis x, line y = 1/3 too.
  const std::vector<Vec2> p = {Vec2(0, 0), Vec2(1, 1), Vec2(2, 0)};
  Vec2 f;
  ASSERT_TRUE(FootFromOrigin(SumsOf(p), FitKind::kOls, &f));
  EXPECT_NEAR(f.x(), 0, 1e-12);
  EXPECT_NEAR(f.y(), 1.0 / 3, 1e-12);
  // A set where they differ: OLS regresses toward the mean, TLS does not.
  Rng rng(3);
  std::vector<Vec2> q;
  for (int i = 0; i < 200; ++i) {
    const double t = rng.Uniform(-5, 5);
    q.emplace_back(t + rng.Normal(0, 1), t + 3 + rng.Normal(0, 1));  // along y = x + 3
  }
  Vec2 fo, ft;
  ASSERT_TRUE(FootFromOrigin(SumsOf(q), FitKind::kOls, &fo));
  ASSERT_TRUE(FootFromOrigin(SumsOf(q), FitKind::kTls, &ft));
  // True line's foot of the origin: (-1.5, 1.5). TLS is consistent; OLS is attenuated.
  EXPECT_NEAR(ft.x(), -1.5, 0.25);
  EXPECT_NEAR(ft.y(), 1.5, 0.25);
  EXPECT_GT((fo - Vec2(-1.5, 1.5)).norm(), (ft - Vec2(-1.5, 1.5)).norm());
}

TEST(LineFit, VerticalSetIsSingularForOlsOnly) {
  const std::vector<Vec2> p = {Vec2(3, -1), Vec2(3, 0.5), Vec2(3, 2)};
  Vec2 f;
  EXPECT_FALSE(FootFromOrigin(SumsOf(p), FitKind::kOls, &f));
  ASSERT_TRUE(FootFromOrigin(SumsOf(p), FitKind::kTls, &f));
  EXPECT_NEAR(f.x(), 3, 1e-12);
  EXPECT_NEAR(f.y(), 0, 1e-12);
  // Horizontal (m = 0) is fine for both.
  const std::vector<Vec2> h = {Vec2(-1, 2), Vec2(0.5, 2), Vec2(4, 2)};
  for (FitKind k : {FitKind::kOls, FitKind::kTls}) {
    ASSERT_TRUE(FootFromOrigin(SumsOf(h), k, &f));
    EXPECT_NEAR(f.x(), 0, 1e-12);
    EXPECT_NEAR(f.y(), 2, 1e-12);
  }
}

TEST(LineFit, DegenerateInputs) {
  Vec2 f;
  EXPECT_FALSE(FootFromOrigin(SumsOf({Vec2(1, 1)}), FitKind::kOls, &f));
  EXPECT_FALSE(FootFromOrigin(SumsOf({Vec2(1, 1)}), FitKind::kTls, &f));
  EXPECT_FALSE(FootFromOrigin(SumsOf({Vec2(1, 1), Vec2(1, 1)}), FitKind::kTls, &f));
  EXPECT_FALSE(FootFromOrigin(LineSums{}, FitKind::kTls, &f));
}

TEST(GlobalResiduals, KnownValues) {
  // (0,0), (1,1), (2,0): vertical residual of y = 1/3 is 1/9 + 4/9 + 1/9 = 2/3; orthogonal
  // is the smaller scatter eigenvalue, also 2/3.
  const std::vector<Vec2> p = {Vec2(0, 0), Vec2(1, 1), Vec2(2, 0)};
  auto r = ComputeResiduals(p);
  EXPECT_NEAR(r.ols_vertical, 2.0 / 3, 1e-12);
  EXPECT_NEAR(r.orthogonal, 2.0 / 3, 1e-12);
  // A tilted line with noise: orthogonal <= vertical, equal to cos^2 of the angle for a
  // line of slope 1 (perpendicular distance = vertical / sqrt(2)).
  const std::vector<Vec2> q = {Vec2(0, 0.1), Vec2(1, 0.9), Vec2(2, 2.1), Vec2(3, 2.9)};
  r = ComputeResiduals(q);
  EXPECT_LE(r.orthogonal, r.ols_vertical);
  EXPECT_GT(r.orthogonal, 0);
  // Exact line (far from the origin): residual ~ 0.
  std::vector<Vec2> line;
  for (int i = 0; i < 300; ++i) line.emplace_back(1000 + 0.1 * i, -500 + 0.05 * i);
  r = ComputeResiduals(line);
  EXPECT_LT(r.ols_vertical, 1e-14);
  EXPECT_LT(r.orthogonal, 1e-9);
  // Vertical set: the OLS metric is infinite, the orthogonal one 0.
  r = ComputeResiduals(std::vector<Vec2>{Vec2(1, 0), Vec2(1, 1), Vec2(1, 5)});
  EXPECT_TRUE(std::isinf(r.ols_vertical));
  EXPECT_NEAR(r.orthogonal, 0, 1e-12);
}

}  // namespace
}  // namespace counterswarm::env::formation
