#include "counterswarm/rl/sac/replay_buffer.h"

#include <gtest/gtest.h>

#include "support/error_of.h"

namespace counterswarm::rl::sac {
namespace {

// Transition k: obs = [k, k+0.5], action = [-k], reward = 10k, next = [k+1, k+1.5], done on
// multiples of 3.
void AddTransition(ReplayBuffer* b, int k) {
  const float fk = static_cast<float>(k);
  const float obs[2] = {fk, fk + 0.5f}, next[2] = {fk + 1, fk + 1.5f}, act[1] = {-fk};
  b->Add(obs, act, 10 * fk, next, k % 3 == 0);
}

TEST(ReplayBuffer, KeepsTheLatestTransitionsAndSamplesWholeOnes) {
  ReplayBuffer b(5, 2, 1);
  for (int k = 0; k < 12; ++k) AddTransition(&b, k);
  EXPECT_EQ(b.size(), 5);
  EXPECT_EQ(b.added(), 12);
  Rng rng(3);
  const fused::SacBatch s = b.Sample(400, rng);
  ASSERT_EQ(s.n, 400);
  std::vector<int> seen(12, 0);
  for (int i = 0; i < 400; ++i) {
    const int k = static_cast<int>(s.obs[2 * i]);
    ASSERT_GE(k, 7) << "only the latest 5 (7..11) are kept";
    ASSERT_LE(k, 11);
    ++seen[k];
    EXPECT_EQ(s.obs[2 * i + 1], k + 0.5f);
    EXPECT_EQ(s.action[i], -static_cast<float>(k));
    EXPECT_EQ(s.reward[i], 10.f * k);
    EXPECT_EQ(s.next_obs[2 * i], k + 1.f);
    EXPECT_EQ(s.done[i], k % 3 == 0 ? 1.f : 0.f);
  }
  for (int k = 7; k <= 11; ++k) EXPECT_GT(seen[k], 50) << "uniform over the kept ones";
}

TEST(ReplayBuffer, SerializesAndRefusesOtherShapes) {
  ReplayBuffer a(4, 2, 1);
  for (int k = 0; k < 6; ++k) AddTransition(&a, k);
  ReplayBuffer b(4, 2, 1);
  b.Deserialize(a.Serialize());
  EXPECT_EQ(b.size(), 4);
  EXPECT_EQ(b.added(), 6);
  Rng r1(9), r2(9);
  const fused::SacBatch x = a.Sample(32, r1);
  std::vector<float> xo(x.obs, x.obs + 64);
  const fused::SacBatch y = b.Sample(32, r2);
  EXPECT_EQ(xo, std::vector<float>(y.obs, y.obs + 64));
  // Adding after a restore overwrites the same slot as the original would.
  AddTransition(&a, 6);
  AddTransition(&b, 6);
  EXPECT_EQ(a.Serialize(), b.Serialize());
  ReplayBuffer other(4, 3, 1);
  EXPECT_NE(testing::ErrorOf([&] { other.Deserialize(a.Serialize()); }).find("dimensions"),
            std::string::npos);
  std::string cut = a.Serialize();
  cut.resize(cut.size() - 4);
  EXPECT_NE(testing::ErrorOf([&] { b.Deserialize(cut); }).find("bytes"), std::string::npos);
  ReplayBuffer empty(4, 2, 1);
  Rng rng(1);
  EXPECT_NE(testing::ErrorOf([&] { empty.Sample(1, rng); }).find("empty"), std::string::npos);
  EXPECT_THROW(ReplayBuffer(0, 2, 1), Error);
}

}  // namespace
}  // namespace counterswarm::rl::sac
