#include "counterswarm/baselines/assignment.h"

#include <algorithm>
#include <numeric>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/rng.h"

namespace counterswarm::baselines {
namespace {

double Total(const std::vector<double>& c, int cols, const std::vector<int>& a) {
  double t = 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] >= 0) t += c[i * cols + a[i]];
  return t;
}

// Best total over all injective maps of min(rows, cols) pairs (brute force).
double BruteForce(const std::vector<double>& c, int rows, int cols) {
  double best = INFINITY;
  if (rows <= cols) {
    std::vector<int> perm(cols);
    std::iota(perm.begin(), perm.end(), 0);
    do {
      double t = 0;
      for (int i = 0; i < rows; ++i) t += c[i * cols + perm[i]];
      best = std::min(best, t);
    } while (std::next_permutation(perm.begin(), perm.end()));
  } else {
    std::vector<int> perm(rows);
    std::iota(perm.begin(), perm.end(), 0);
    do {
      double t = 0;
      for (int j = 0; j < cols; ++j) t += c[perm[j] * cols + j];
      best = std::min(best, t);
    } while (std::next_permutation(perm.begin(), perm.end()));
  }
  return best;
}

void ExpectValid(const std::vector<int>& a, int rows, int cols) {
  std::vector<int> used(cols, 0);
  int pairs = 0;
  for (int x : a) {
    if (x < 0) continue;
    ASSERT_LT(x, cols);
    EXPECT_EQ(used[x]++, 0);
    ++pairs;
  }
  EXPECT_EQ(pairs, std::min(rows, cols));
}

TEST(Assignment, HandCases) {
  // Classic 3 × 3: optimum 5 (row0→1, row1→0, row2→2).
  const std::vector<double> c = {4, 1, 3, 2, 0, 5, 3, 2, 2};
  const auto a = SolveAssignment(c, 3, 3);
  EXPECT_EQ(a, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(Total(c, 3, a), 5.0);
  // Greedy trap: the cheapest entry (0) is not in the optimum.
  const std::vector<double> trap = {0, 1, 1, 100};
  EXPECT_EQ(SolveAssignment(trap, 2, 2), (std::vector<int>{1, 0}));
  // Rectangular: 2 rows, 3 columns; and 3 rows, 2 columns (one row unassigned).
  const std::vector<double> wide = {5, 1, 9, 1, 5, 9};
  EXPECT_EQ(SolveAssignment(wide, 2, 3), (std::vector<int>{1, 0}));
  const std::vector<double> tall = {5, 1, 1, 5, 0, 0};
  const auto t = SolveAssignment(tall, 3, 2);
  ExpectValid(t, 3, 2);
  EXPECT_DOUBLE_EQ(Total(tall, 2, t), 1.0);
  EXPECT_TRUE(SolveAssignment({}, 0, 0).empty());
  EXPECT_EQ(SolveAssignment({}, 2, 0), (std::vector<int>{-1, -1}));
}

TEST(Assignment, OptimalAgainstBruteForce) {
  Rng rng(17);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + static_cast<int>(rng.UniformInt(6));
    const int cols = 1 + static_cast<int>(rng.UniformInt(6));
    std::vector<double> c(rows * cols);
    for (auto& x : c) x = trial % 3 == 0 ? static_cast<double>(rng.UniformInt(4)) : rng.Uniform(-5, 10);
    const auto a = SolveAssignment(c, rows, cols);
    ExpectValid(a, rows, cols);
    EXPECT_NEAR(Total(c, cols, a), BruteForce(c, rows, cols), 1e-9) << rows << "x" << cols;
  }
}

TEST(Assignment, BadInput) {
  EXPECT_THROW(SolveAssignment({1, 2, 3}, 2, 2), Error);
  EXPECT_THROW(SolveAssignment({1, NAN, 3, 4}, 2, 2), Error);
  EXPECT_THROW(SolveAssignment({}, -1, 0), Error);
}

}  // namespace
}  // namespace counterswarm::baselines
