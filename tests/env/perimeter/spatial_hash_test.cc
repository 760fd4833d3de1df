#include "counterswarm/env/perimeter/spatial_hash.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/rng.h"

namespace counterswarm::env::perimeter {
namespace {

std::vector<int> Within(const SpatialHash& h, const std::vector<float>& x,
                        const std::vector<float>& y, float qx, float qy, float r) {
  std::vector<int> out;
  h.ForEachCandidate(qx, qy, r, [&](int i, float px, float py) {
    EXPECT_EQ(px, x[i]);
    EXPECT_EQ(py, y[i]);
    const float dx = x[i] - qx, dy = y[i] - qy;
    if (dx * dx + dy * dy <= r * r) out.push_back(i);
  });
  std::sort(out.begin(), out.end());
  return out;
}

TEST(SpatialHash, RadiusQueriesMatchBruteForce) {
  Rng rng(3);
  for (float cell : {0.5f, 2.f, 7.f}) {
    const int n = 500;
    std::vector<float> x(n), y(n);
    std::vector<uint8_t> include(n);
    for (int i = 0; i < n; ++i) {
      x[i] = static_cast<float>(rng.Uniform(-30, 30));
      y[i] = static_cast<float>(rng.Uniform(-30, 30));
      include[i] = rng.Bernoulli(0.8);
    }
    SpatialHash h;
    h.Reserve(n, cell);
    h.Build(x.data(), y.data(), include.data(), n);
    for (int q = 0; q < 200; ++q) {
      const float qx = static_cast<float>(rng.Uniform(-35, 35));
      const float qy = static_cast<float>(rng.Uniform(-35, 35));
      for (float r : {0.3f, cell, 3.5f * cell}) {  // below, at and above the cell size
        std::vector<int> brute;
        for (int i = 0; i < n; ++i) {
          const float dx = x[i] - qx, dy = y[i] - qy;
          if (include[i] && dx * dx + dy * dy <= r * r) brute.push_back(i);
        }
        EXPECT_EQ(Within(h, x, y, qx, qy, r), brute) << "cell " << cell << " r " << r;
      }
    }
  }
}

TEST(SpatialHash, EachPointReportedOnce) {
  // Many points in a few cells, a query block far larger than 3 × 3 cells.
  std::vector<float> x, y;
  for (int i = 0; i < 100; ++i) {
    x.push_back(0.01f * i);
    y.push_back(-0.02f * i);
  }
  SpatialHash h;
  h.Reserve(100, 0.1f);
  h.Build(x.data(), y.data(), nullptr, 100);
  std::vector<int> seen(100, 0);
  h.ForEachCandidate(0.5f, -1.f, 10.f, [&](int i, float, float) { ++seen[i]; });
  for (int i = 0; i < 100; ++i) EXPECT_EQ(seen[i], 1) << i;
}

TEST(SpatialHash, RebuildReplacesPoints) {
  std::vector<float> x = {0, 10}, y = {0, 0};
  SpatialHash h;
  h.Reserve(2, 1.f);
  h.Build(x.data(), y.data(), nullptr, 2);
  EXPECT_EQ(Within(h, x, y, 0, 0, 1), std::vector<int>{0});
  x[0] = 10.5f;
  h.Build(x.data(), y.data(), nullptr, 2);
  EXPECT_TRUE(Within(h, x, y, 0, 0, 1).empty());
  EXPECT_EQ(Within(h, x, y, 10, 0, 1), (std::vector<int>{0, 1}));
}

TEST(SpatialHash, SparsePointsEnlargeTheCellsAndStayExact) {
  // 10 points over a million metres: the grid cannot afford 0.5 m cells.
  std::vector<float> x, y;
  for (int i = 0; i < 10; ++i) {
    x.push_back(1e5f * i - 3e5f);
    y.push_back(-7e4f * i);
  }
  SpatialHash h;
  h.Reserve(10, 0.5f);
  h.Build(x.data(), y.data(), nullptr, 10);
  EXPECT_GT(h.built_cell(), 0.5f);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(Within(h, x, y, x[i], y[i], 0.5f), std::vector<int>{i});
  EXPECT_TRUE(Within(h, x, y, 5.f, 5.f, 1.f).empty());
}

TEST(SpatialHash, EmptyAndFarQueries) {
  std::vector<float> x = {1, 2}, y = {1, 2};
  std::vector<uint8_t> none = {0, 0};
  SpatialHash h;
  h.Reserve(2, 1.f);
  h.Build(x.data(), y.data(), none.data(), 2);
  EXPECT_TRUE(Within(h, x, y, 1, 1, 5).empty());
  h.Build(x.data(), y.data(), nullptr, 2);
  EXPECT_TRUE(Within(h, x, y, 1e9f, -1e9f, 1).empty());
  EXPECT_EQ(Within(h, x, y, 1.5f, 1.5f, 1e9f), (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace counterswarm::env::perimeter
