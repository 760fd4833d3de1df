#include "counterswarm/eval/wilson_interval.h"

#include <gtest/gtest.h>

namespace counterswarm::eval {
namespace {

TEST(WilsonInterval, MatchesPublishedValues) {
  // Newcombe (1998), Table I: 81 of 263 -> [0.2553, 0.3662]; 15 of 148 -> [0.0624, 0.1605].
  auto [lo, hi] = WilsonInterval(81, 263);
  EXPECT_NEAR(lo, 0.2553, 5e-4);
  EXPECT_NEAR(hi, 0.3662, 5e-4);
  std::tie(lo, hi) = WilsonInterval(15, 148);
  EXPECT_NEAR(lo, 0.0624, 5e-4);
  EXPECT_NEAR(hi, 0.1605, 5e-4);
}

TEST(WilsonInterval, StaysInsideTheUnitIntervalAtTheExtremes) {
  auto [lo, hi] = WilsonInterval(20, 20);
  EXPECT_NEAR(lo, 0.8389, 5e-4);  // 20/20 still leaves room below 1
  EXPECT_EQ(hi, 1.0);
  std::tie(lo, hi) = WilsonInterval(0, 20);
  EXPECT_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 0.1611, 5e-4);
  std::tie(lo, hi) = WilsonInterval(0, 0);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
}

TEST(WilsonInterval, NarrowsWithMoreTrials) {
  const auto a = WilsonInterval(5, 10), b = WilsonInterval(500, 1000);
  EXPECT_LT(b.second - b.first, (a.second - a.first) / 5);
  EXPECT_LT(a.first, 0.5);
  EXPECT_GT(a.second, 0.5);
}

}  // namespace
}  // namespace counterswarm::eval
