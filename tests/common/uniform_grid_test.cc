#include "counterswarm/common/uniform_grid.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/rng.h"

namespace counterswarm {
namespace {

// Points within r of (qx, qy) found through the grid, ascending; checks that the grid
// reports the stored coordinates and each point once.
template <class T>
std::vector<int> Within(const UniformGrid2<T>& g, const std::vector<T>& x,
                        const std::vector<T>& y, T qx, T qy, T r) {
  std::vector<int> out;
  g.ForEachCandidate(qx, qy, r, [&](int i, T px, T py) {
    EXPECT_EQ(px, x[i]);
    EXPECT_EQ(py, y[i]);
    const T dx = x[i] - qx, dy = y[i] - qy;
    if (dx * dx + dy * dy <= r * r) out.push_back(i);
  });
  const size_t n = out.size();
  std::sort(out.begin(), out.end());
  EXPECT_EQ(std::unique(out.begin(), out.end()) - out.begin(), static_cast<std::ptrdiff_t>(n));
  return out;
}

template <class T>
class UniformGridTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(UniformGridTest, Scalars);

TYPED_TEST(UniformGridTest, RadiusQueriesMatchBruteForce) {
  using T = TypeParam;
  Rng rng(3);
  for (T cell : {T(0.5), T(2), T(7)}) {
    const int n = 500;
    std::vector<T> x(n), y(n);
    std::vector<uint8_t> include(n);
    for (int i = 0; i < n; ++i) {
      x[i] = static_cast<T>(rng.Uniform(-30, 30));
      y[i] = static_cast<T>(rng.Uniform(-30, 30));
      include[i] = rng.Bernoulli(0.8);
    }
    UniformGrid2<T> g;
    g.Reserve(n, cell);
    g.Build(x.data(), y.data(), include.data(), n);
    EXPECT_EQ(g.size(), std::count(include.begin(), include.end(), 1));
    for (int q = 0; q < 200; ++q) {
      const T qx = static_cast<T>(rng.Uniform(-35, 35));
      const T qy = static_cast<T>(rng.Uniform(-35, 35));
      for (T r : {T(0.3), cell, T(3.5) * cell}) {  // below, at and above the cell size
        std::vector<int> brute;
        for (int i = 0; i < n; ++i) {
          const T dx = x[i] - qx, dy = y[i] - qy;
          if (include[i] && dx * dx + dy * dy <= r * r) brute.push_back(i);
        }
        EXPECT_EQ(Within(g, x, y, qx, qy, r), brute) << "cell " << cell << " r " << r;
      }
    }
  }
}

TYPED_TEST(UniformGridTest, StridedPointsAreReadInPlace) {
  using T = TypeParam;
  // Interleaved (x, y) pairs, as Eigen 2-vectors lie in memory.
  const std::vector<T> xy = {0, 0, 5, 5, 0.5, 0.25, 100, -3};
  UniformGrid2<T> g;
  g.Reserve(4, T(1));
  g.Build(&xy[0], &xy[1], nullptr, 4, /*stride=*/2);
  std::vector<int> got;
  g.ForEachCandidate(T(0), T(0), T(1), [&](int i, T px, T py) {
    EXPECT_EQ(px, xy[2 * i]);
    EXPECT_EQ(py, xy[2 * i + 1]);
    if (std::hypot(px, py) <= 1) got.push_back(i);
  });
  EXPECT_EQ(got, (std::vector<int>{0, 2}));
}

TYPED_TEST(UniformGridTest, EachPointReportedOnceInIndexOrderWithinACell) {
  using T = TypeParam;
  // Many points in a few cells, a query block far larger than 3 x 3 cells.
  std::vector<T> x, y;
  for (int i = 0; i < 100; ++i) {
    x.push_back(T(0.01) * i);
    y.push_back(T(-0.02) * i);
  }
  UniformGrid2<T> g;
  g.Reserve(100, T(0.1));
  g.Build(x.data(), y.data(), nullptr, 100);
  std::vector<int> seen(100, 0);
  g.ForEachCandidate(T(0.5), T(-1), T(10), [&](int i, T, T) { ++seen[i]; });
  for (int i = 0; i < 100; ++i) EXPECT_EQ(seen[i], 1) << i;
  // One cell holding every point: index order.
  UniformGrid2<T> one;
  one.Reserve(100, T(1000));
  one.Build(x.data(), y.data(), nullptr, 100);
  std::vector<int> order;
  one.ForEachCandidate(T(0), T(0), T(1), [&](int i, T, T) { order.push_back(i); });
  ASSERT_EQ(order.size(), 100u);
  EXPECT_TRUE(std::is_sorted(order.begin(), order.end()));
}

TYPED_TEST(UniformGridTest, RebuildReplacesPointsAndReserveKeepsStorage) {
  using T = TypeParam;
  std::vector<T> x = {0, 10}, y = {0, 0};
  UniformGrid2<T> g;
  g.Reserve(2, T(1));
  g.Build(x.data(), y.data(), nullptr, 2);
  EXPECT_EQ(Within(g, x, y, T(0), T(0), T(1)), std::vector<int>{0});
  x[0] = T(10.5);
  g.Reserve(1, T(1));  // smaller: storage kept, two points still fit
  g.Build(x.data(), y.data(), nullptr, 2);
  EXPECT_TRUE(Within(g, x, y, T(0), T(0), T(1)).empty());
  EXPECT_EQ(Within(g, x, y, T(10), T(0), T(1)), (std::vector<int>{0, 1}));
}

TYPED_TEST(UniformGridTest, SparsePointsEnlargeTheCellsAndStayExact) {
  using T = TypeParam;
  // 10 points over a million metres: the grid cannot afford 0.5 m cells.
  std::vector<T> x, y;
  for (int i = 0; i < 10; ++i) {
    x.push_back(T(1e5) * i - T(3e5));
    y.push_back(T(-7e4) * i);
  }
  UniformGrid2<T> g;
  g.Reserve(10, T(0.5));
  g.Build(x.data(), y.data(), nullptr, 10);
  EXPECT_GT(g.built_cell(), T(0.5));
  EXPECT_LE(g.nx() * g.ny(), 64);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(Within(g, x, y, x[i], y[i], T(0.5)), std::vector<int>{i});
  }
  EXPECT_TRUE(Within(g, x, y, T(5), T(5), T(1)).empty());
}

TYPED_TEST(UniformGridTest, EmptyFarAndNanInputs) {
  using T = TypeParam;
  std::vector<T> x = {1, 2, std::nan("")}, y = {1, 2, 0};
  std::vector<uint8_t> none = {0, 0, 0};
  UniformGrid2<T> g;
  g.Reserve(3, T(1));
  g.Build(x.data(), y.data(), none.data(), 3);
  EXPECT_TRUE(Within(g, x, y, T(1), T(1), T(5)).empty());
  g.Build(x.data(), y.data(), nullptr, 2);
  EXPECT_TRUE(Within(g, x, y, T(1e9), T(-1e9), T(1)).empty());
  EXPECT_EQ(Within(g, x, y, T(1.5), T(1.5), T(1e9)), (std::vector<int>{0, 1}));
  // A NaN point is binned but never within any distance; the others are unaffected.
  g.Build(x.data(), y.data(), nullptr, 3);
  int nan_seen = 0;
  g.ForEachCandidate(T(1.5), T(1.5), T(10), [&](int i, T, T) { nan_seen += i == 2; });
  EXPECT_LE(nan_seen, 1);
  std::vector<int> finite;
  g.ForEachCandidate(T(1.5), T(1.5), T(10), [&](int i, T px, T py) {
    if (std::hypot(px - T(1.5), py - T(1.5)) <= 10) finite.push_back(i);
  });
  std::sort(finite.begin(), finite.end());
  EXPECT_EQ(finite, (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace counterswarm
