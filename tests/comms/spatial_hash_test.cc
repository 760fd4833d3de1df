#include "counterswarm/comms/spatial_hash.h"

#include <algorithm>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/rng.h"

namespace counterswarm::comms {
namespace {

// Every agent within the cell size of a query is reported (superset property), for dense,
// sparse (cells enlarged) and single-point swarms.
void CheckSuperset(const std::vector<Vec2>& p, double r) {
  LinkScratch s;
  SpatialHash h;
  h.Build(p, r, &s);
  EXPECT_GE(h.cell_m(), r);
  EXPECT_LE(static_cast<double>(h.nx()) * h.ny(), 4.0 * p.size() + 16.0);
  for (size_t j = 0; j < p.size(); ++j) {
    std::set<int> near;
    h.ForEachNear(p[j], s, [&](int i) { EXPECT_TRUE(near.insert(i).second) << "duplicate"; });
    for (size_t i = 0; i < p.size(); ++i) {
      if ((p[i] - p[j]).norm() <= r) {
        EXPECT_TRUE(near.count(static_cast<int>(i))) << i << " " << j;
      }
    }
  }
}

TEST(SpatialHash, FindsAllNeighboursDense) {
  Rng rng(1);
  std::vector<Vec2> p(500);
  for (auto& q : p) q = Vec2(rng.Uniform(-20, 20), rng.Uniform(-20, 20));
  CheckSuperset(p, 3.0);
}

TEST(SpatialHash, SparseSwarmEnlargesCells) {
  Rng rng(2);
  std::vector<Vec2> p(50);
  for (auto& q : p) q = Vec2(rng.Uniform(-1e4, 1e4), rng.Uniform(-1e4, 1e4));
  p[1] = p[0] + Vec2(0.5, 0.0);
  CheckSuperset(p, 1.0);
}

TEST(SpatialHash, DegenerateInputs) {
  CheckSuperset({Vec2(1, 1)}, 1.0);
  CheckSuperset({Vec2(1, 1), Vec2(1, 1), Vec2(1, 1)}, 0.5);
  // All on one vertical line.
  std::vector<Vec2> p;
  for (int i = 0; i < 40; ++i) p.emplace_back(0.0, 0.3 * i);
  CheckSuperset(p, 1.0);
}

TEST(SpatialHash, QueryOutsideTheBox) {
  std::vector<Vec2> p = {Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)};
  LinkScratch s;
  SpatialHash h;
  h.Build(p, 2.0, &s);
  std::vector<int> got;
  h.ForEachNear(Vec2(-1.5, -0.5), s, [&](int i) { got.push_back(i); });
  EXPECT_TRUE(std::find(got.begin(), got.end(), 0) != got.end());
}

}  // namespace
}  // namespace counterswarm::comms
