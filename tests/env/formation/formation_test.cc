#include "counterswarm/env/formation/formation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/comms/radio_model.h"
#include "counterswarm/common/config.h"
#include "support/error_of.h"

namespace counterswarm::env::formation {
namespace {

FormationConfig Config(int n, const std::string& radio, const std::string& order = "sequential",
                       const std::string& fit = "ols") {
  FormationConfig c;
  c.agents = n;
  c.radio = comms::ParseRadioSpec(radio);
  c.update_order = order;
  c.fit = fit;
  return c;
}

using testing::ErrorOf;

TEST(Formation, SpawnDensityAndSeeds) {
  FormationSim a(Config(200, "full"), 7), b(Config(200, "disk:3"), 7), c(Config(200, "full"), 8);
  EXPECT_NEAR(a.spawn_radius(), std::sqrt(200 / (0.22 * M_PI)), 1e-12);
  double max_r = 0;
  for (int i = 0; i < 200; ++i) {
    max_r = std::max(max_r, a.positions()[i].norm());
    EXPECT_EQ(a.positions()[i], b.positions()[i]);  // same seed -> same spawn, any radio
  }
  EXPECT_LE(max_r, a.spawn_radius());
  EXPECT_GT(max_r, 0.9 * a.spawn_radius());
  EXPECT_NE(a.positions()[0], c.positions()[0]);
}

TEST(Formation, FullRadioTwentyFiveAgentsFormANearPerfectLine) {
  for (const char* order : {"sequential", "synchronous"}) {
    for (uint64_t seed : {1, 2, 3}) {
      FormationSim sim(Config(25, "full", order), seed);
      const FormationResult r = sim.Run();
      EXPECT_TRUE(r.converged) << order << " seed " << seed;
      EXPECT_LT(r.rounds, 150) << order << " seed " << seed;  // limit is 500
      // Every agent ends within the 0.002 dead-band of the common line: residual ~ N * 1e-6.
      EXPECT_LT(r.ols_residual, 1e-3) << order << " seed " << seed;
      EXPECT_LT(r.orth_residual, 1e-3) << order << " seed " << seed;
      EXPECT_DOUBLE_EQ(r.mean_in_degree, 24.0);
    }
  }
}

TEST(Formation, DiskThreeLeavesResidualOrdersOfMagnitudeLarger) {
  double full = 0, disk = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    full = std::max(full, FormationSim(Config(25, "full"), seed).Run().ols_residual);
    disk += FormationSim(Config(25, "disk:3"), seed).Run().ols_residual / 5;
  }
  EXPECT_GT(disk, 1000 * full) << "full " << full << " disk:3 " << disk;
}

TEST(Formation, DeterministicPerSeed) {
  for (const char* radio : {"pister_hack", "friis_lower"}) {
    FormationSim a(Config(60, radio), 11), b(Config(60, radio), 11), c(Config(60, radio), 12);
    const auto ra = a.Run(), rb = b.Run(), rc = c.Run();
    EXPECT_EQ(ra.rounds, rb.rounds);
    EXPECT_EQ(ra.links, rb.links);
    EXPECT_EQ(ra.ols_residual, rb.ols_residual);
    for (int i = 0; i < 60; ++i) EXPECT_EQ(a.positions()[i], b.positions()[i]);
    EXPECT_NE(ra.links, rc.links);
  }
}

TEST(Formation, StepsNeverExceedMaxStep) {
  FormationSim sim(Config(80, "pister_hack"), 3);
  std::vector<Vec2> before(sim.positions().begin(), sim.positions().end());
  for (int r = 0; r < 30; ++r) {
    const RoundInfo info = sim.Round();
    double longest = 0;
    for (int i = 0; i < 80; ++i) {
      const double step = (sim.positions()[i] - before[i]).norm();
      EXPECT_LE(step, 0.1 + 1e-12);
      longest = std::max(longest, step);
      before[i] = sim.positions()[i];
    }
    EXPECT_NEAR(info.max_step, longest, 1e-12);
  }
}

// Ten agents on y = 0 and one off the line; synchronous, so every agent acts on the same
// start positions and its step can be computed here independently.
TEST(Formation, StepRuleAndDeadBand) {
  for (double h : {0.5, 0.02, 0.0015}) {
    FormationConfig c = Config(11, "full", "synchronous");
    FormationSim sim(c, 1);
    std::vector<Vec2> p;
    for (int i = 0; i < 10; ++i) p.emplace_back(i - 4.5, 0.0);
    p.emplace_back(0.25, h);
    sim.SetPositions(p);
    const RoundInfo info = sim.Round();
    int moved = 0;
    for (int i = 0; i < 11; ++i) {
      LineSums s;
      for (const auto& q : p) s.Add(q.x() - p[i].x(), q.y() - p[i].y());
      Vec2 foot;
      ASSERT_TRUE(FootFromOrigin(s, FitKind::kOls, &foot));
      const double e = foot.norm();
      const double step = e > 0.002 ? std::min(0.1, e - 0.001) : 0.0;
      const Vec2 want = e > 0.002 ? Vec2(p[i] + foot * (step / e)) : p[i];
      EXPECT_NEAR((sim.positions()[i] - want).norm(), 0.0, 1e-12) << "h " << h << " agent " << i;
      moved += step > 0.001;
    }
    EXPECT_EQ(info.moved, moved) << h;
    if (h == 0.5) {
      EXPECT_NEAR((sim.positions()[10] - p[10]).norm(), 0.1, 1e-12);
    }
    if (h == 0.0015) {
      EXPECT_EQ(info.moved, 0);  // everyone inside the dead-band
    }
  }
}

TEST(Formation, AlreadyALineConvergesInRoundOne) {
  FormationSim sim(Config(30, "full"), 1);
  std::vector<Vec2> p;
  for (int i = 0; i < 30; ++i) p.emplace_back(0.3 * i, 0.5 * 0.3 * i - 2);
  sim.SetPositions(p);
  const auto r = sim.Run();
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.rounds, 1);
  EXPECT_LT(r.ols_residual, 1e-20);
}

TEST(Formation, IsolatedAgentsDoNotMove) {
  FormationSim sim(Config(3, "disk:0.5"), 1);
  sim.SetPositions(std::vector<Vec2>{Vec2(0, 0), Vec2(5, 1), Vec2(-3, 4)});
  const auto r = sim.Run();
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.rounds, 1);
  EXPECT_EQ(r.links, 0);
  EXPECT_EQ(sim.positions()[1], Vec2(5, 1));
}

TEST(Formation, TlsHandlesVerticalLines) {
  // Agents zig-zagging about the vertical line x = 1 (y = m x + c is near-singular there):
  // TLS agents settle on a (near-)vertical line.
  std::vector<Vec2> p;
  for (int i = 0; i < 20; ++i) p.emplace_back(1.0 + (i % 2 ? 0.05 : -0.05), 0.5 * i);
  FormationSim tls(Config(20, "full", "sequential", "tls"), 1);
  tls.SetPositions(p);
  const auto r = tls.Run();
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.orth_residual, 1e-3);
  for (const auto& q : tls.positions()) EXPECT_NEAR(q.x(), 1.0, 0.05);
}

TEST(Formation, RoundLimitCountsAsNotConverged) {
  FormationConfig c = Config(100, "full");
  c.max_rounds = 5;
  const auto r = FormationSim(c, 1).Run();
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.rounds, 5);
}

TEST(Formation, LatencyDelaysInformation) {
  FormationConfig c = Config(25, "full");
  c.radio.latency_rounds = 3;
  FormationSim sim(c, 1);
  for (int r = 1; r <= 3; ++r) {
    const auto info = sim.Round();
    EXPECT_EQ(info.links, 0) << r;
    EXPECT_EQ(info.moved, 0) << r;
  }
  EXPECT_EQ(sim.Round().links, 25 * 24);
  // Still converges (rounds 1..3 of silence are not convergence).
  FormationSim again(c, 1);
  const auto res = again.Run();
  EXPECT_TRUE(res.converged);
  EXPECT_GT(res.rounds, 3);
  EXPECT_LT(res.ols_residual, 1e-2);
}

TEST(Formation, BandwidthCapLimitsMessages) {
  FormationConfig c = Config(50, "full");
  c.radio.bandwidth = 4;
  FormationSim sim(c, 2);
  const auto info = sim.Round();
  EXPECT_EQ(info.links, 50 * 4);
}

// RecordLinks keeps, per round, exactly the senders the radio delivered to each agent: the
// test replays the radio from the outside with the sim's seed (radio draws from
// Rng(seed, 1)) and the positions before and after each round, and compares.
std::vector<std::vector<int32_t>> Heard(const FormationSim& sim) {
  std::vector<std::vector<int32_t>> out;
  for (int i = 0; i < sim.config().agents; ++i) {
    const auto h = sim.heard(i);
    out.emplace_back(h.begin(), h.end());
  }
  return out;
}

TEST(Formation, RecordedLinksAreTheRadiosDeliveriesSequential) {
  // Sequential, no latency: agent i's senders are drawn when it acts, from the positions
  // then (agents before it already moved), with the round's key.
  for (const char* radio : {"disk:3", "pister_hack", "full"}) {
    const FormationConfig c = Config(30, radio);
    FormationSim sim(c, 5);
    sim.RecordLinks(true);
    const auto model = comms::MakeRadioModel(c.radio);
    Rng rng(5, 1);
    comms::LinkScratch scratch;
    int64_t some = 0, missing = 0;
    for (int round = 0; round < 8; ++round) {
      const std::vector<Vec2> before(sim.positions().begin(), sim.positions().end());
      const auto info = sim.Round();
      const std::vector<Vec2> after(sim.positions().begin(), sim.positions().end());
      const uint64_t key = rng.NextU64();
      const auto heard = Heard(sim);
      int64_t total = 0;
      for (int i = 0; i < c.agents; ++i) {
        std::vector<Vec2> at(before);
        std::copy(after.begin(), after.begin() + i, at.begin());
        std::vector<int32_t> want;
        model->Incoming(at, i, key, &scratch, &want);
        EXPECT_EQ(heard[i], want) << radio << " round " << round + 1 << " agent " << i;
        total += static_cast<int64_t>(heard[i].size());
        some += !heard[i].empty();
        missing += static_cast<int64_t>(heard[i].size()) < c.agents - 1;
      }
      EXPECT_EQ(total, info.links) << radio;
    }
    EXPECT_GT(some, 0) << radio;
    if (std::string(radio) != "full") {
      EXPECT_GT(missing, 0) << radio << ": nothing was lost";
    }
  }
}

TEST(Formation, RecordedLinksAreTheRadiosDeliveriesWithLatency) {
  // Synchronous with one round of latency: the links a RadioChannel stepped on the
  // start-of-round positions delivers.
  FormationConfig c = Config(30, "pister_hack", "synchronous");
  c.radio.latency_rounds = 1;
  FormationSim sim(c, 9);
  sim.RecordLinks(true);
  comms::RadioChannel channel(c.radio);
  Rng rng(9, 1);
  for (int round = 0; round < 6; ++round) {
    const std::vector<Vec2> before(sim.positions().begin(), sim.positions().end());
    const auto info = sim.Round();
    const comms::LinkSet& links = channel.Step(before, rng);
    const auto heard = Heard(sim);
    for (int i = 0; i < c.agents; ++i) {
      const auto s = links.senders(i);
      EXPECT_EQ(heard[i], std::vector<int32_t>(s.begin(), s.end())) << round + 1 << " " << i;
    }
    EXPECT_EQ(info.links, links.num_links());
    if (round == 0) {
      EXPECT_EQ(info.links, 0);  // nothing arrives before the latency
    }
  }
}

TEST(Formation, RecordingLinksChangesNothingElse) {
  FormationSim a(Config(40, "disk:10"), 3), b(Config(40, "disk:10"), 3);
  b.RecordLinks(true);
  const auto ra = a.Run(), rb = b.Run();
  EXPECT_EQ(ra.rounds, rb.rounds);
  EXPECT_EQ(ra.ols_residual, rb.ols_residual);
  EXPECT_EQ(ra.links, rb.links);
  EXPECT_TRUE(a.heard(0).empty());  // off by default
}

TEST(Formation, BadInput) {
  EXPECT_NE(ErrorOf([] { FormationSim(Config(1, "full"), 1); }).find("agents must be >= 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { FormationSim(Config(0, "full"), 1); }).find("agents"), std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<FormationConfig>("[radio]\nmodel = \"tin_can\""); })
                .find("unknown radio model 'tin_can'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              config::FromString<FormationConfig>("[radio]\nmodel = \"disk\"\nrange_m = -3");
            }).find("range_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<FormationConfig>("update_order = \"random\""); })
                .find("update_order"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<FormationConfig>("fit = \"spline\""); }).find("fit"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<FormationConfig>("deadband_min = 0.01"); })
                .find("deadband_max"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<FormationConfig>("max_step = 0"); }).find("max_step"),
            std::string::npos);
  FormationSim sim(Config(3, "full"), 1);
  EXPECT_THROW(sim.SetPositions(std::vector<Vec2>{Vec2(0, 0)}), Error);
}

}  // namespace
}  // namespace counterswarm::env::formation
