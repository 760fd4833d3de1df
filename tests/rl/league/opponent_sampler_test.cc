#include "counterswarm/rl/league/opponent_sampler.h"

#include <vector>

#include <gtest/gtest.h>

#include "support/error_of.h"

namespace counterswarm::rl::league {
namespace {

std::vector<double> Frequencies(const OpponentSampler& s, int n, int draws) {
  std::vector<double> f(n, 0.0);
  Rng rng(11);
  for (int i = 0; i < draws; ++i) f[s.Draw(rng)] += 1.0 / draws;
  return f;
}

TEST(OpponentSampler, DeltaZeroDrawsEveryPastGenerationEquallyOften) {
  const OpponentSampler s(5, 0.0, Sampling::kUniform);  // generations 0..4
  EXPECT_EQ(s.first(), 0);
  EXPECT_EQ(s.last(), 4);
  const auto f = Frequencies(s, 5, 200000);
  for (int g = 0; g < 5; ++g) EXPECT_NEAR(f[g], 0.2, 0.005) << g;
  EXPECT_DOUBLE_EQ(s.Probability(2), 0.2);
  EXPECT_EQ(OpponentSampler(1, 0.0, Sampling::kUniform).last(), 0) << "generation 1: random only";
}

TEST(OpponentSampler, DeltaHalfKeepsTheLatestHalf) {
  const OpponentSampler s(5, 0.5, Sampling::kUniform);  // ⌊0.5·4⌋ = 2: generations 2..4
  EXPECT_EQ(s.first(), 2);
  const auto f = Frequencies(s, 5, 150000);
  EXPECT_EQ(f[0] + f[1], 0.0);
  for (int g = 2; g < 5; ++g) EXPECT_NEAR(f[g], 1.0 / 3, 0.006) << g;
  const OpponentSampler t(4, 0.5, Sampling::kUniform);  // ⌊0.5·3⌋ = 1: generations 1..3
  EXPECT_EQ(t.first(), 1);
  EXPECT_EQ(OpponentSampler(5, 1.0, Sampling::kUniform).first(), 4) << "δ = 1: the latest only";
}

TEST(OpponentSampler, LatestShareMixesThePredecessorIntoTheWindow) {
  // s = 0.5 at generation 5, δ = 0: generation 4 in 0.5 + 0.5/5 of the episodes, the others
  // in 0.5/5 each.
  const OpponentSampler s(5, 0.0, Sampling::kUniform, 0.5);
  EXPECT_DOUBLE_EQ(s.Probability(4), 0.6);
  EXPECT_DOUBLE_EQ(s.Probability(0), 0.1);
  const auto f = Frequencies(s, 5, 200000);
  EXPECT_NEAR(f[4], 0.6, 0.005);
  for (int g = 0; g < 4; ++g) EXPECT_NEAR(f[g], 0.1, 0.004) << g;
  // s = 1 is δ = 1; s = 0 draws exactly as without the option (the same random stream).
  const auto only = Frequencies(OpponentSampler(5, 0.0, Sampling::kUniform, 1.0), 5, 1000);
  EXPECT_DOUBLE_EQ(only[4], 1.0);
  Rng a(3), b(3);
  const OpponentSampler plain(5, 0.0, Sampling::kUniform), zero(5, 0.0, Sampling::kUniform, 0.0);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(plain.Draw(a), zero.Draw(b));
  // A window of one generation (generation 1; δ = 1) takes no draw for the share either, so
  // a league's generation 1 is the same with and without the option.
  for (const int n : {1, 4}) {
    const double delta = n == 1 ? 0.0 : 1.0;
    Rng c(5), d(5);
    const OpponentSampler off(n, delta, Sampling::kUniform), half(n, delta, Sampling::kUniform, 0.5);
    for (int i = 0; i < 100; ++i) EXPECT_EQ(off.Draw(c), half.Draw(d)) << n;
    EXPECT_EQ(c.Uniform(), d.Uniform()) << n;
  }
  // With PFSP the share goes on top of the PFSP weights.
  OpponentSampler p(3, 0.0, Sampling::kPfsp, 0.25);
  for (int i = 0; i < 98; ++i) p.Record(0, true);  // random always wins, generation 2 never
  for (int i = 0; i < 98; ++i) p.Record(2, false);
  EXPECT_NEAR(p.Probability(2), 0.25 + 0.75 * (1.0 / 100) / (99.0 / 100 + 0.5 + 1.0 / 100), 1e-12);
  EXPECT_NEAR(p.Probability(0) + p.Probability(1) + p.Probability(2), 1.0, 1e-12);
}

TEST(OpponentSampler, PfspMeetsTheOpponentsThatStillWinMoreOften) {
  OpponentSampler s(3, 0.0, Sampling::kPfsp);  // 0, 1, 2
  for (int i = 0; i < 98; ++i) s.Record(0, false);  // the trainee always beats random
  for (int i = 0; i < 98; ++i) s.Record(2, true);   // generation 2 always beats it
  for (int i = 0; i < 98; ++i) s.Record(1, i % 2 == 0);
  // Weights (w + 1) / (n + 2): 1/100, 50/100, 99/100.
  EXPECT_NEAR(s.Probability(0), 1.0 / 150, 1e-12);
  EXPECT_NEAR(s.Probability(2), 99.0 / 150, 1e-12);
  const auto f = Frequencies(s, 3, 150000);
  EXPECT_NEAR(f[1], 50.0 / 150, 0.006);
  EXPECT_NEAR(f[2], 99.0 / 150, 0.006);
}

TEST(OpponentSampler, BadInputIsAnError) {
  EXPECT_NE(testing::ErrorOf([] { OpponentSampler(3, 1.5, Sampling::kUniform); })
                .find("league.delta must be in [0, 1], got 1.5"),
            std::string::npos);
  EXPECT_THROW(OpponentSampler(3, -0.1, Sampling::kUniform), Error);
  EXPECT_THROW(OpponentSampler(0, 0.0, Sampling::kUniform), Error);
  EXPECT_NE(testing::ErrorOf([] { OpponentSampler(3, 0.0, Sampling::kUniform, 1.2); })
                .find("league.latest_share must be in [0, 1], got 1.2"),
            std::string::npos);
  EXPECT_NE(testing::ErrorOf([] { ParseSampling("elo"); }).find("\"uniform\" or \"pfsp\""),
            std::string::npos);
}

}  // namespace
}  // namespace counterswarm::rl::league
