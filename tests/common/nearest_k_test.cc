#include "counterswarm/common/nearest_k.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/rng.h"

namespace counterswarm {
namespace {

TEST(NearKey, OrdersByDistanceThenIndex) {
  EXPECT_LT(NearKey(1.f, 9), NearKey(2.f, 0));
  EXPECT_LT(NearKey(1.f, 3), NearKey(1.f, 4));
  EXPECT_LT(NearKey(0.f, 7), NearKey(1e-30f, 0));
  EXPECT_EQ(NearIndex(NearKey(3.5f, 12345)), 12345);
  EXPECT_EQ(NearDistanceBits(NearKey(4.f, 1)), std::bit_cast<uint32_t>(4.f));
}

// The k smallest, ascending, for counts around the insertion-sort threshold and k above,
// at and below the count; the same for packed keys and (distance, index) pairs.
TEST(SelectNearest, KeepsTheKNearestAscending) {
  Rng rng(5);
  for (int count : {0, 1, 7, 32, 33, 100}) {
    for (int k : {0, 1, 5, 32, 40, 200}) {
      std::vector<uint64_t> keys;
      std::vector<std::pair<double, int32_t>> pairs;
      for (int i = 0; i < count; ++i) {
        // Coarse distances so that ties (broken by index) occur.
        const float d2 = static_cast<float>(rng.UniformInt(10));
        keys.push_back(NearKey(d2, i));
        pairs.emplace_back(d2, i);
      }
      std::vector<uint64_t> expect = keys;
      std::sort(expect.begin(), expect.end());
      expect.resize(std::min(count, k));
      const int kept = SelectNearest(keys.data(), count, k);
      ASSERT_EQ(kept, std::min(count, k));
      keys.resize(kept);
      EXPECT_EQ(keys, expect) << count << " " << k;
      const int kept_pairs = SelectNearest(pairs.data(), count, k);
      ASSERT_EQ(kept_pairs, kept);
      for (int s = 0; s < kept; ++s) {
        EXPECT_EQ(pairs[s].second, NearIndex(expect[s]));
        EXPECT_EQ(static_cast<float>(pairs[s].first),
                  std::bit_cast<float>(NearDistanceBits(expect[s])));
      }
    }
  }
}

}  // namespace
}  // namespace counterswarm
