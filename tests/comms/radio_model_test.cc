#include "counterswarm/comms/radio_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/comms/link_draw.h"
#include "counterswarm/comms/pdr.h"

namespace counterswarm::comms {
namespace {

RadioConfig Spec(const std::string& s) { return ParseRadioSpec(s); }

std::vector<Vec2> RandomDisk(int n, double density, uint64_t seed) {
  Rng rng(seed);
  const double r = std::sqrt(n / (density * std::numbers::pi));
  std::vector<Vec2> p(n);
  for (auto& q : p) {
    const double rad = r * std::sqrt(rng.Uniform()), a = 2 * std::numbers::pi * rng.Uniform();
    q = Vec2(rad * std::cos(a), rad * std::sin(a));
  }
  return p;
}

// --- Monte Carlo: link frequencies within 3 sigma of the analytic PDR --------------------
struct McCase {
  std::string spec;
  std::vector<double> distances;
};

class MonteCarlo : public ::testing::TestWithParam<McCase> {};

TEST_P(MonteCarlo, LinkFrequencyMatchesAnalyticPdr) {
  const auto model = MakeRadioModel(Spec(GetParam().spec));
  constexpr int kSenders = 200, kRounds = 150;  // 30000 Bernoulli draws per distance
  Rng rng(42);
  LinkScratch scratch;
  std::vector<int32_t> senders;
  for (double d : GetParam().distances) {
    // Receiver 0 at the origin, senders on a circle of radius d.
    std::vector<Vec2> p(kSenders + 1, Vec2::Zero());
    for (int i = 1; i <= kSenders; ++i) {
      const double a = 2 * std::numbers::pi * i / kSenders;
      p[i] = Vec2(d * std::cos(a), d * std::sin(a));
    }
    int64_t hits = 0;
    for (int r = 0; r < kRounds; ++r) {
      model->Incoming(p, 0, rng.NextU64(), &scratch, &senders);
      hits += static_cast<int64_t>(senders.size());
    }
    const double n = static_cast<double>(kSenders) * kRounds;
    const double pdr = model->DeliveryProbability(d);
    ASSERT_GT(pdr, 0.02) << GetParam().spec << " d=" << d << ": pick a distance inside the fade";
    ASSERT_LT(pdr, 0.98) << GetParam().spec << " d=" << d;
    const double sigma = std::sqrt(pdr * (1 - pdr) / n);
    EXPECT_NEAR(hits / n, pdr, 3 * sigma) << GetParam().spec << " at d = " << d << " m";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Models, MonteCarlo,
    ::testing::Values(McCase{"friis_lower", {3.0, 4.5, 6.0}},
                      McCase{"friis_average", {30.0, 45.0, 60.0}},
                      McCase{"friis_upper", {300.0, 450.0, 600.0}},
                      McCase{"pister_hack", {10.0, 50.0, 200.0}},
                      McCase{"log_distance", {30.0, 46.0, 65.0}}),
    [](const auto& param_info) { return param_info.param.spec; });

TEST(RadioModel, AnalyticProbabilities) {
  // friis_lower at 3 m: -80.046 - 9.542 = -89.588 dBm -> PDR table.
  const auto fl = MakeRadioModel(Spec("friis_lower"));
  EXPECT_NEAR(fl->DeliveryProbability(3.0), PdrFromRssi(-80.046 - 20 * std::log10(3.0)), 1e-12);
  EXPECT_NEAR(fl->range_m(), std::pow(10.0, (97.0 - 80.046) / 20.0), 1e-9);
  EXPECT_EQ(fl->DeliveryProbability(0.5), 1.0);
  EXPECT_EQ(fl->DeliveryProbability(7.1), 0.0);
  // pister_hack: mean of PDR(Friis(d) - u), u ~ U(0, 40), by brute-force quadrature.
  const auto ph = MakeRadioModel(Spec("pister_hack"));
  for (double d : {1.0, 20.0, 150.0, 600.0}) {
    double sum = 0;
    const int m = 400000;
    for (int k = 0; k < m; ++k) sum += PdrFromRssi(FriisRssi_dBm(d) - 40.0 * (k + 0.5) / m);
    EXPECT_NEAR(ph->DeliveryProbability(d), sum / m, 1e-6) << d;
  }
  // log_distance: Phi(margin / sigma); margin 0 at 10^(49.954 / 30) m -> 0.5.
  const auto ld = MakeRadioModel(Spec("log_distance"));
  EXPECT_NEAR(ld->DeliveryProbability(std::pow(10.0, 49.954 / 30.0)), 0.5, 1e-9);
  // Clipped at 4 sigma = 16 dB: range where the margin is -16 dB.
  EXPECT_NEAR(ld->range_m(), std::pow(10.0, (49.954 + 16.0) / 30.0), 1e-6);
  // max_range_m caps any model.
  auto capped = Spec("full");
  capped.max_range_m = 5;
  const auto fc = MakeRadioModel(capped);
  EXPECT_EQ(fc->range_m(), 5.0);
  EXPECT_EQ(fc->DeliveryProbability(5.0), 1.0);
  EXPECT_EQ(fc->DeliveryProbability(5.0001), 0.0);
}

TEST(RadioModel, FullLinksEveryOrderedPair) {
  const auto m = MakeRadioModel(Spec("full"));
  const auto p = RandomDisk(30, 0.22, 3);
  Rng rng(1);
  LinkSet links;
  m->Links(p, rng, &links);
  EXPECT_EQ(links.num_links(), 30 * 29);
  for (int j = 0; j < 30; ++j) {
    EXPECT_EQ(links.in_degree(j), 29);
    EXPECT_FALSE(links.Has(j, j));
  }
}

TEST(RadioModel, DiskEdges) {
  const auto m = MakeRadioModel(Spec("disk:3"));
  // 0-1 exactly at R (linked), 0-2 just beyond R, 1-2 far.
  const std::vector<Vec2> p = {Vec2(0, 0), Vec2(3, 0), Vec2(0, -3.000001)};
  Rng rng(1);
  LinkSet links;
  for (LinkPath path : {LinkPath::kBruteForce, LinkPath::kSpatialHash}) {
    m->Links(p, rng, &links, path);
    EXPECT_TRUE(links.Has(0, 1));
    EXPECT_TRUE(links.Has(1, 0));
    EXPECT_FALSE(links.Has(0, 2));
    EXPECT_FALSE(links.Has(2, 0));
    EXPECT_FALSE(links.Has(1, 2));
    EXPECT_EQ(links.num_links(), 2);
  }
  EXPECT_EQ(m->DeliveryProbability(3.0), 1.0);
  EXPECT_EQ(m->DeliveryProbability(3.0 + 1e-9), 0.0);
}

TEST(RadioModel, DeterministicPerSeedAndResampledEveryRound) {
  const auto m = MakeRadioModel(Spec("pister_hack"));
  const auto p = RandomDisk(60, 0.22, 5);
  Rng a(9), b(9), c(10);
  LinkSet la, lb, lc, la2;
  m->Links(p, a, &la);
  m->Links(p, b, &lb);
  m->Links(p, c, &lc);
  EXPECT_EQ(la, lb);
  EXPECT_FALSE(la == lc);
  m->Links(p, a, &la2);  // next round, same positions: fresh draws
  EXPECT_FALSE(la == la2);
}

TEST(RadioModel, AsymmetricByDefaultSymmetricOnRequest) {
  const auto p = RandomDisk(80, 0.22, 6);
  auto count_asym = [&](const RadioConfig& c) {
    const auto m = MakeRadioModel(c);
    Rng rng(3);
    LinkSet l;
    m->Links(p, rng, &l);
    int asym = 0;
    for (int j = 0; j < 80; ++j)
      for (int i : l.senders(j)) asym += !l.Has(j, i);
    return asym;
  };
  auto c = Spec("friis_lower");
  EXPECT_GT(count_asym(c), 0);
  c.symmetric = true;
  EXPECT_EQ(count_asym(c), 0);
}

TEST(RadioModel, KNearestExact) {
  // Agents on a jittered grid: all distances distinct.
  Rng jitter(4);
  std::vector<Vec2> p;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) p.emplace_back(x + 0.1 * jitter.Uniform(), y + 0.1 * jitter.Uniform());
  const int n = static_cast<int>(p.size());
  for (int k : {1, 3, 10, 100}) {
    const auto m = MakeRadioModel(Spec("k_nearest:" + std::to_string(k)));
    Rng rng(1);
    LinkSet l;
    m->Links(p, rng, &l);
    for (int j = 0; j < n; ++j) {
      std::vector<std::pair<double, int>> all;
      for (int i = 0; i < n; ++i)
        if (i != j) all.emplace_back((p[i] - p[j]).squaredNorm(), i);
      std::sort(all.begin(), all.end());
      std::vector<int32_t> want;
      for (int t = 0; t < std::min(k, n - 1); ++t) want.push_back(all[t].second);
      std::sort(want.begin(), want.end());
      const auto got = l.senders(j);
      EXPECT_EQ(std::vector<int32_t>(got.begin(), got.end()), want) << "k=" << k << " j=" << j;
    }
  }
}

TEST(RadioModel, BandwidthCapNearestExact) {
  const auto p = RandomDisk(120, 0.22, 7);
  auto c = Spec("friis_average");  // random channel, range ~70 m
  const auto uncapped = MakeRadioModel(c);
  c.bandwidth = 5;
  const auto capped = MakeRadioModel(c);
  LinkSet lu, lc;
  uncapped->LinksWithKey(p, 1234, &lu);
  capped->LinksWithKey(p, 1234, &lc);
  for (int j = 0; j < 120; ++j) {
    std::vector<std::pair<double, int>> heard;
    for (int i : lu.senders(j)) heard.emplace_back((p[i] - p[j]).squaredNorm(), i);
    std::sort(heard.begin(), heard.end());
    std::vector<int32_t> want;
    for (size_t t = 0; t < std::min<size_t>(5, heard.size()); ++t) want.push_back(heard[t].second);
    std::sort(want.begin(), want.end());
    const auto got = lc.senders(j);
    EXPECT_EQ(std::vector<int32_t>(got.begin(), got.end()), want) << j;
  }
}

TEST(RadioModel, BandwidthCapRandomIsUniformSubset) {
  // One receiver hearing 20 senders (full radio), cap 4, random order.
  std::vector<Vec2> p(21, Vec2::Zero());
  for (int i = 1; i <= 20; ++i) p[i] = Vec2(i, 0);
  auto c = Spec("full");
  c.bandwidth = 4;
  c.bandwidth_order = "random";
  const auto m = MakeRadioModel(c);
  Rng rng(11);
  LinkScratch s;
  std::vector<int32_t> senders;
  std::vector<int> chosen(21, 0);
  const int rounds = 5000;
  for (int r = 0; r < rounds; ++r) {
    m->Incoming(p, 0, rng.NextU64(), &s, &senders);
    ASSERT_EQ(senders.size(), 4u);
    ASSERT_TRUE(std::is_sorted(senders.begin(), senders.end()));
    ASSERT_TRUE(std::adjacent_find(senders.begin(), senders.end()) == senders.end());
    for (int i : senders) ++chosen[i];
  }
  const double pr = 4.0 / 20.0, sigma = std::sqrt(pr * (1 - pr) / rounds);
  for (int i = 1; i <= 20; ++i) EXPECT_NEAR(chosen[i] / double(rounds), pr, 3.5 * sigma) << i;
  // A receiver with fewer messages than the cap keeps all of them.
  c.bandwidth = 50;
  const auto big = MakeRadioModel(c);
  big->Incoming(p, 0, 5, &s, &senders);
  EXPECT_EQ(senders.size(), 20u);
}

// --- spatial hash path == O(N^2) path ---------------------------------------------------
class HashEqualsBrute : public ::testing::TestWithParam<std::string> {};

TEST_P(HashEqualsBrute, SameLinksSameDraws) {
  auto c = Spec(GetParam());
  if (GetParam() == "k_nearest:4") c.max_range_m = 6;  // k-nearest hashes only with a range
  const auto m = MakeRadioModel(c);
  ASSERT_TRUE(std::isfinite(m->range_m()));
  const auto p = RandomDisk(2500, 0.22, 8);
  for (uint64_t key : {77ull}) {
    LinkSet brute, hash;
    m->LinksWithKey(p, key, &brute, LinkPath::kBruteForce);
    m->LinksWithKey(p, key, &hash, LinkPath::kSpatialHash);
    EXPECT_GT(brute.num_links(), 0);
    EXPECT_EQ(brute, hash) << GetParam() << " links " << brute.num_links() << " vs "
                           << hash.num_links();
  }
}

INSTANTIATE_TEST_SUITE_P(Models, HashEqualsBrute,
                         ::testing::Values("disk:3", "disk:10", "friis_lower", "friis_average",
                                           "log_distance", "k_nearest:4"),
                         [](const auto& param_info) {
                           std::string s = param_info.param;
                           std::replace(s.begin(), s.end(), ':', '_');
                           return s;
                         });

TEST(RadioModel, HashEqualsBruteWithOptions) {
  const auto p = RandomDisk(2500, 0.22, 9);
  auto c = Spec("friis_lower");
  c.symmetric = true;
  c.bandwidth = 3;
  for (const char* order : {"nearest", "random"}) {
    c.bandwidth_order = order;
    const auto m = MakeRadioModel(c);
    LinkSet brute, hash;
    m->LinksWithKey(p, 5, &brute, LinkPath::kBruteForce);
    m->LinksWithKey(p, 5, &hash, LinkPath::kSpatialHash);
    EXPECT_EQ(brute, hash) << order;
  }
}

TEST(RadioModel, IncomingEqualsRoundLinks) {
  const auto p = RandomDisk(150, 0.22, 10);
  for (const char* spec : {"full", "disk:3", "friis_lower", "pister_hack", "k_nearest:3"}) {
    const auto m = MakeRadioModel(Spec(spec));
    LinkSet l;
    m->LinksWithKey(p, 99, &l);
    LinkScratch s;
    std::vector<int32_t> senders;
    for (int j = 0; j < 150; ++j) {
      m->Incoming(p, j, 99, &s, &senders);
      const auto want = l.senders(j);
      ASSERT_EQ(senders, std::vector<int32_t>(want.begin(), want.end())) << spec << " " << j;
    }
  }
}

TEST(RadioChannel, LatencyDeliversRoundsLater) {
  auto c = Spec("pister_hack");
  c.latency_rounds = 2;
  RadioChannel channel(c);
  const auto model = MakeRadioModel(Spec("pister_hack"));
  Rng rng_channel(4), rng_ref(4);
  std::vector<LinkSet> decided;
  for (int t = 0; t < 6; ++t) {
    const auto p = RandomDisk(40, 0.22, 100 + t);  // positions change every round
    const LinkSet& got = channel.Step(p, rng_channel);
    decided.emplace_back();
    model->Links(p, rng_ref, &decided.back());
    if (t < 2) {
      EXPECT_EQ(got.num_links(), 0) << t;
      EXPECT_EQ(got.num_agents(), 40);
    } else {
      EXPECT_EQ(got, decided[t - 2]) << t;
    }
  }
  c.latency_rounds = 0;
  RadioChannel now(c);
  Rng r1(4), r2(4);
  LinkSet ref;
  const auto p = RandomDisk(40, 0.22, 1);
  model->Links(p, r2, &ref);
  EXPECT_EQ(now.Step(p, r1), ref);
}

TEST(RadioModel, BadInput) {
  RadioConfig c;
  c.model = "smoke_signals";
  EXPECT_THROW(MakeRadioModel(c), Error);
  c = Spec("disk:3");
  c.range_m = -1;
  EXPECT_THROW(MakeRadioModel(c), Error);
  EXPECT_THROW(ParseRadioSpec("disk:-1"), Error);
  // Empty and single-agent swarms are valid inputs with no links.
  const auto m = MakeRadioModel(Spec("pister_hack"));
  LinkSet l;
  Rng rng(1);
  m->Links(std::vector<Vec2>{}, rng, &l);
  EXPECT_EQ(l.num_links(), 0);
  m->Links(std::vector<Vec2>{Vec2(0, 0)}, rng, &l);
  EXPECT_EQ(l.num_agents(), 1);
  EXPECT_EQ(l.num_links(), 0);
}

TEST(LinkDraw, UniformsAreInOpenUnitIntervalAndIndependentOfOrder) {
  EXPECT_GT(UniformHi(0), 0.0);
  EXPECT_LT(UniformHi(~0ull), 1.0);
  EXPECT_GT(UniformLo(0), 0.0);
  EXPECT_LT(UniformLo(~0ull), 1.0);
  // Pinned bits, computed independently (splitmix64 finalizer, link_draw.h): a pair's draw
  // is a fixed function of (round key, a, b, salt), the same in every build and every call,
  // which replays and the spatial-hash == brute-force property rely on.
  EXPECT_EQ(LinkBits(5, 1, 2), 0x4aa0d329b3c841c5ull);
  EXPECT_EQ(LinkBits(5, 2, 1), 0xa4346491f03be5eaull);
  EXPECT_EQ(LinkBits(5, 1, 2, 1), 0xf5fb33d8d517baa8ull);
  EXPECT_NE(LinkBits(5, 1, 2), LinkBits(5, 2, 1));
  EXPECT_NE(LinkBits(5, 1, 2), LinkBits(6, 1, 2));
  EXPECT_NE(LinkBits(5, 1, 2, 0), LinkBits(5, 1, 2, 1));
  // Mean of the uniforms over many keys ~ 1/2.
  double s = 0;
  for (uint32_t i = 0; i < 100000; ++i) s += UniformHi(LinkBits(1, i, i + 1)) + UniformLo(LinkBits(1, i, 7));
  EXPECT_NEAR(s / 200000, 0.5, 0.005);
}

}  // namespace
}  // namespace counterswarm::comms
