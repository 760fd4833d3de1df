// PS-PPO: GAE and the clipped loss against hand-computed values, determinism, checkpoints,
// bad input, and a short seeded run on a 2 v 2 arena that must clearly beat random.
#include "counterswarm/rl/ppo/perimeter_ppo.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "counterswarm/baselines/perimeter_baselines.h"
#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/io/metrics_csv.h"
#include "counterswarm/nn/embedding.h"
#include "support/error_of.h"
#include "support/temp_dir.h"

namespace counterswarm::rl::ppo {
namespace {

TEST(Gae, MatchesHandComputedValues) {
  // One agent, 3 steps, no episode end: γ = 0.9, λ = 0.8.
  const float r[3] = {1, 2, 3}, v[3] = {0.5f, 1, 1.5f}, d[3] = {0, 0, 0}, last[1] = {2};
  float adv[3], ret[3];
  ComputeGae(r, v, d, last, 3, 1, 0.9, 0.8, adv, ret);
  // δ2 = 3 + 0.9·2 − 1.5 = 3.3;  δ1 = 2 + 0.9·1.5 − 1 = 2.35;  δ0 = 1 + 0.9·1 − 0.5 = 1.4
  // A2 = 3.3;  A1 = 2.35 + 0.72·3.3 = 4.726;  A0 = 1.4 + 0.72·4.726 = 4.80272
  EXPECT_NEAR(adv[2], 3.3, 1e-5);
  EXPECT_NEAR(adv[1], 4.726, 1e-5);
  EXPECT_NEAR(adv[0], 4.80272, 1e-5);
  EXPECT_NEAR(ret[0], 4.80272 + 0.5, 1e-5);
}

TEST(Gae, EpisodeEndCutsBootstrapPerAgent) {
  // Two agents, 2 steps, row-major (t·N + n). Agent 0's episode ends at t = 0.
  const float r[4] = {1, 10, 2, 20}, v[4] = {0, 0, 0, 0}, d[4] = {1, 0, 0, 0};
  const float last[2] = {5, 7};
  float adv[4], ret[4];
  ComputeGae(r, v, d, last, 2, 2, 0.5, 1.0, adv, ret);
  EXPECT_NEAR(adv[0], 1.0, 1e-6);               // terminal: no bootstrap from t = 1
  EXPECT_NEAR(adv[2], 2 + 0.5 * 5, 1e-6);       // agent 0, t = 1: bootstraps last value
  EXPECT_NEAR(adv[3], 20 + 0.5 * 7, 1e-6);      // agent 1, t = 1
  EXPECT_NEAR(adv[1], 10 + 0.5 * 23.5, 1e-6);   // agent 1, t = 0: δ0 + γλ·A1
}

TEST(PpoLoss, MatchesHandComputedValues) {
  // ρ = 1.5 with A = 1 (clipped at 1.2), ρ = 0.5 with A = −1 (clipped at 0.8), ε = 0.2.
  auto new_logp = torch::tensor({std::log(1.5f), std::log(0.5f)}).requires_grad_(true);
  auto old_logp = torch::zeros({2});
  auto adv = torch::tensor({1.f, -1.f});
  auto values = torch::tensor({1.f, 2.f}), old_values = torch::tensor({0.5f, 2.5f});
  auto returns = torch::zeros({2});
  PpoLossOptions o;
  o.clip = 0.2;
  o.value_coef = 0.5;
  o.entropy_coef = 0.01;
  const auto entropy = torch::tensor(1.5f);
  auto l = PpoLossTerms(new_logp, old_logp, adv, values, old_values, returns, entropy, o);
  EXPECT_NEAR(l.policy.item<double>(), -(1.2 - 0.8) / 2, 1e-6);
  EXPECT_NEAR(l.value.item<double>(), 0.5 * (1 + 4) / 2, 1e-6);
  EXPECT_NEAR(l.entropy.item<double>(), 1.5, 1e-6);
  EXPECT_NEAR(l.total.item<double>(), -0.2 + 0.5 * 1.25 - 0.01 * 1.5, 1e-6);
  EXPECT_NEAR(l.clip_fraction, 1.0, 1e-9);
  EXPECT_NEAR(l.approx_kl, ((0.5 - std::log(1.5)) + (-0.5 - std::log(0.5))) / 2, 1e-6);
  // Both samples are clipped on the pessimistic side: no policy gradient.
  l.policy.backward();
  EXPECT_NEAR(new_logp.grad().abs().sum().item<double>(), 0.0, 1e-9);
  // Clipped value loss: V_clip = (0.7, 2.3) → max((1, 4), (0.49, 5.29)) → ½·(1 + 5.29)/2.
  o.value_clip = 0.2;
  auto lc = PpoLossTerms(new_logp, old_logp, adv, values, old_values, returns, entropy, o);
  EXPECT_NEAR(lc.value.item<double>(), 0.5 * (1 + 5.29) / 2, 1e-5);
}

TEST(PpoLoss, UnclippedSampleHasTheSurrogateGradient) {
  // ρ = 1.1 inside the clip range: ∂/∂logp of −ρA/B = −ρA/B.
  auto new_logp = torch::tensor({std::log(1.1f)}).requires_grad_(true);
  auto l = PpoLossTerms(new_logp, torch::zeros({1}), torch::tensor({2.f}), torch::zeros({1}),
                        torch::zeros({1}), torch::zeros({1}), torch::tensor(0.f), {});
  l.policy.backward();
  EXPECT_NEAR(new_logp.grad().item<double>(), -1.1 * 2.0, 1e-5);
  EXPECT_NEAR(l.clip_fraction, 0.0, 1e-9);
}

TrainConfig TinyConfig(const std::string& embedding, uint64_t seed = 1) {
  TrainConfig c;
  c.env.num_defenders = 2;
  c.env.num_attackers = 2;
  c.model.embedding.kind = embedding;
  c.model.embedding.hidden = 32;
  c.model.embedding.set_dim = 16;
  c.ppo.num_envs = 16;
  c.ppo.rollout_steps = 32;
  c.ppo.minibatch_size = 256;
  c.run.seed = seed;
  c.run.torch_threads = 1;
  return c;
}

TEST(PerimeterPpo, SameSeedGivesIdenticalRolloutsAndUpdates) {
  PerimeterPpo a(TinyConfig("attention", 7)), b(TinyConfig("attention", 7));
  PerimeterPpo other(TinyConfig("attention", 8));
  for (int i = 0; i < 2; ++i) {
    a.Iterate();
    b.Iterate();
    other.Iterate();
  }
  EXPECT_EQ(a.EnvStateHash(), b.EnvStateHash());
  EXPECT_EQ(a.ParameterChecksum(), b.ParameterChecksum());
  EXPECT_NE(a.EnvStateHash(), other.EnvStateHash());
  EXPECT_NE(a.ParameterChecksum(), other.ParameterChecksum());
  EXPECT_EQ(a.env_steps(), 2 * 16 * 32);
  EXPECT_EQ(a.agent_steps(), 2 * 16 * 32 * 2);
}

// The centralized critic's input (perimeter_ppo.h, CentralizedInput): team means of the
// defenders' own positions, the live fraction of attacker slots, the nearest and the mean
// live attacker distance to the region centre -- the same row for every defender of an
// env, whatever frame the observation is in.
TEST(CentralizedInput, MatchesHandComputedTeamFeatures) {
  // One env, two defenders at (1, 0) and (3, 0); three attacker slots: live at (4, 3)
  // (5 from the centre) and (0, 2) (2 from it), and a dead one at (10, 0).
  const float att[3][2] = {{4, 3}, {0, 2}, {10, 0}};
  const float self[2][2] = {{1, 0}, {3, 0}};
  auto make = [&](bool absolute) {
    nn::SetBatch b;
    b.self = torch::tensor({self[0][0], self[0][1], self[1][0], self[1][1]}).view({2, 2});
    b.mates = torch::zeros({2, 1, 2});
    b.mate_mask = torch::ones({2, 1});
    b.foes = torch::zeros({2, 3, 3});
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 3; ++j) {
        b.foes[i][j][0] = att[j][0] - (absolute ? 0.f : self[i][0]);
        b.foes[i][j][1] = att[j][1] - (absolute ? 0.f : self[i][1]);
      }
    }
    b.foe_mask = torch::tensor({1.f, 1.f, 0.f, 1.f, 1.f, 0.f}).view({2, 3});
    return b;
  };
  for (bool absolute : {false, true}) {
    const auto x = CentralizedInput(make(absolute), 1, 2, absolute);
    ASSERT_EQ(x.size(0), 2);
    ASSERT_EQ(x.size(1), 2 + 3);
    const float want[5] = {2.f, 0.f, 2.f / 3.f, 2.f, 3.5f};  // centroid, live, nearest, mean
    for (int row = 0; row < 2; ++row) {
      for (int k = 0; k < 5; ++k) {
        EXPECT_NEAR(x[row][k].item<float>(), want[k], 1e-5)
            << "row " << row << " feature " << k << (absolute ? " (absolute)" : " (relative)");
      }
    }
  }
}

// The loops of CentralizedInput and RegionCentredSets against their tensor formulation
// (the code they replaced) on random batches with random masks, both frames.
TEST(CentralizedInput, LoopsEqualTheTensorFormulation) {
  torch::manual_seed(11);
  const int64_t envs = 5, d = 4, rows = envs * d;
  nn::SetBatch b{torch::randn({rows, 2}), torch::randn({rows, 3, 3}),
                 (torch::rand({rows, 3}) > 0.4).to(torch::kFloat32), torch::randn({rows, 6, 3}),
                 (torch::rand({rows, 6}) > 0.5).to(torch::kFloat32)};
  b.foe_mask[0].zero_();  // a defender that sees no attacker
  for (bool absolute : {false, true}) {
    auto p = b.foes.narrow(2, 0, 2);
    if (!absolute) p = p + b.self.narrow(1, 0, 2).unsqueeze(1);
    const auto dist = p.norm(2, -1);
    auto nearest = std::get<0>(dist.masked_fill(b.foe_mask <= 0.5, 1e3).min(1));
    nearest = torch::where(nearest > 999.0, torch::zeros_like(nearest), nearest);
    const auto mean_dist = nn::MaskedMean(dist.unsqueeze(-1), b.foe_mask).squeeze(-1);
    auto team = [&](const torch::Tensor& x) { return x.reshape({envs, d, -1}).mean(1); };
    const auto want = torch::cat({team(b.self), team(b.foe_mask.sum(1, true) / 6.0),
                                  team(nearest), team(mean_dist)},
                                 1)
                          .repeat_interleave(d, 0);
    const auto got = CentralizedInput(b, envs, d, absolute);
    ASSERT_EQ(got.sizes(), want.sizes());
    EXPECT_TRUE(torch::allclose(got, want, 1e-5, 1e-5)) << (absolute ? "absolute" : "relative");
  }
  const auto own = b.self.narrow(1, 0, 2).unsqueeze(1);
  auto foes = b.foes.clone();
  foes.narrow(2, 0, 2).add_(own);
  auto mates = b.mates.clone();
  mates.narrow(2, 0, 2).add_(own);
  const auto v = RegionCentredSets(b);
  EXPECT_TRUE(torch::allclose(v.foes, foes * b.foe_mask.unsqueeze(-1)));
  EXPECT_TRUE(torch::allclose(v.mates, mates * b.mate_mask.unsqueeze(-1)));
}

// With ppo.centralized_critic the critic reads the global features (its value changes
// with them) and the actor does not; training with it differs from training without it.
TEST(PerimeterPpo, CentralizedCriticReadsTheGlobalViewOnly) {
  auto c = TinyConfig("mean");
  c.ppo.centralized_critic = true;
  PerimeterPpo p(c);
  const auto spec = env::perimeter::MakeSpec(c.env);
  ASSERT_EQ(p.model()->critic_extra_dim(), CentralizedDim(spec));
  ASSERT_EQ(CentralizedDim(spec), spec.self_dim + 3);

  {
    torch::NoGradGuard no_grad;
    torch::manual_seed(3);
    namespace ep = env::perimeter;
    auto obs = ObsTensors::Zeros(4, ep::MakeEnvSpec(c.env));
    auto& f = obs.fields;
    f[ep::kSelf].copy_(torch::randn(f[ep::kSelf].sizes()));
    f[ep::kFoes].copy_(torch::randn(f[ep::kFoes].sizes()));
    f[ep::kFoeMask].fill_(1.f);
    f[ep::kMateMask].fill_(1.f);
    const auto batch = obs.Batch(p.layout());
    const auto extra = torch::randn({4, CentralizedDim(spec)});
    const auto v1 = p.model()->Value(batch, extra);
    const auto v2 = p.model()->Value(batch, extra + 1.f);
    EXPECT_GT((v1 - v2).abs().max().item<double>(), 1e-4) << "the critic ignores its global input";
    const auto [mu1, va] = p.model()->MeanAndValue(batch, extra);
    const auto [mu2, vb] = p.model()->MeanAndValue(batch, extra + 1.f);
    EXPECT_TRUE(torch::equal(mu1, mu2)) << "the actor must not see the critic's global input";
    EXPECT_TRUE(torch::equal(va, v1));
    EXPECT_TRUE(torch::equal(vb, v2));
  }

  auto d = c;
  d.ppo.centralized_critic = false;
  PerimeterPpo decentralized(d);
  EXPECT_EQ(decentralized.model()->critic_extra_dim(), 0);
  const auto st = p.Iterate();
  decentralized.Iterate();
  EXPECT_TRUE(std::isfinite(st.value_loss));
  EXPECT_TRUE(std::isfinite(st.policy_loss));
  EXPECT_NE(p.ParameterChecksum(), decentralized.ParameterChecksum());
}

// The perimeter's critic sets (RegionCentredSets, its adapter's critic_sets): relative
// entries shifted by the observer's own position, padding zero; absolute observations are
// left as observed; the trained model's critic view uses them.
TEST(PerimeterPpo, CriticViewIsRegionCentredForRelativeObservations) {
  torch::manual_seed(4);
  nn::SetBatch b{torch::randn({3, 2}), torch::randn({3, 2, 2}),
                 torch::tensor({{1.f, 0.f}, {1.f, 1.f}, {0.f, 0.f}}), torch::randn({3, 4, 3}),
                 torch::ones({3, 4})};
  const auto v = RegionCentredSets(b);
  EXPECT_TRUE(torch::allclose(v.foes.narrow(2, 0, 2), b.foes.narrow(2, 0, 2) + b.self.unsqueeze(1)));
  EXPECT_TRUE(torch::equal(v.foes.select(2, 2), b.foes.select(2, 2)));  // alive flag unshifted
  EXPECT_TRUE(torch::equal(v.mates[0][1], torch::zeros({2})));           // padding stays 0
  EXPECT_TRUE(torch::allclose(v.mates[1], b.mates[1] + b.self[1]));

  auto c = TinyConfig("mean");
  EXPECT_TRUE(static_cast<bool>(PerimeterAdapter(c.env).critic_sets));
  c.env.observation.absolute = true;
  EXPECT_FALSE(static_cast<bool>(PerimeterAdapter(c.env).critic_sets));
  PerimeterPpo p(TinyConfig("mean"));
  const auto extra = torch::randn({3, p.model()->critic_extra_dim()});
  nn::SetBatch small{b.self, b.mates.narrow(1, 0, 1), b.mate_mask.narrow(1, 0, 1),
                     b.foes.narrow(1, 0, 2), b.foe_mask.narrow(1, 0, 2)};
  const auto view = p.model()->CriticView(small, extra);
  EXPECT_TRUE(torch::equal(view.self, extra));
  EXPECT_TRUE(torch::allclose(view.foes, RegionCentredSets(small).foes));
}

// ppo.normalize_advantages: per minibatch, (A − mean) / (sample std + 1e-8).
TEST(NormalizeAdvantages, ZeroMeanUnitSampleStd) {
  const auto a = torch::tensor({1.f, 2.f, 3.f, 4.f});
  const auto n = NormalizeAdvantages(a);
  const double sd = std::sqrt(5.0 / 3.0);  // unbiased: Σ(x − 2.5)² / (4 − 1) = 5/3
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(n[i].item<double>(), (i + 1 - 2.5) / sd, 1e-6) << i;
  EXPECT_NEAR(n.mean().item<double>(), 0.0, 1e-6);
  EXPECT_NEAR(n.std().item<double>(), 1.0, 1e-6);
  // Invariant to shifting and scaling the advantages (up to the 1e-8).
  EXPECT_TRUE(torch::allclose(NormalizeAdvantages(a * 100.f - 7.f), n, 1e-5, 1e-6));
  // A constant batch becomes zeros (finite), a single sample is left as it is.
  const auto flat = NormalizeAdvantages(torch::full({5}, 3.f));
  EXPECT_EQ(flat.abs().max().item<float>(), 0.f);
  EXPECT_EQ(NormalizeAdvantages(torch::tensor({2.5f})).item<float>(), 2.5f);
  // Bit for bit the arithmetic of the update (training results stay identical).
  torch::manual_seed(1);
  const auto r = torch::randn({257}) * 3.f + 1.f;
  EXPECT_TRUE(torch::equal(NormalizeAdvantages(r), (r - r.mean()) / (r.std() + 1e-8)));
}

TEST(PerimeterPpo, AdvantageNormalisationIsAppliedInTheUpdate) {
  auto on = TinyConfig("mean", 4), off = TinyConfig("mean", 4);
  off.ppo.normalize_advantages = false;
  PerimeterPpo a(on), b(off);
  EXPECT_EQ(a.ParameterChecksum(), b.ParameterChecksum());
  a.Iterate();
  b.Iterate();
  EXPECT_EQ(a.EnvStateHash(), b.EnvStateHash());  // same rollout ...
  EXPECT_NE(a.ParameterChecksum(), b.ParameterChecksum());  // ... another update
}

TEST(PerimeterPpo, CheckpointRoundTripRestoresModelOptimizerAndCounters) {
  PerimeterPpo a(TinyConfig("mean", 3));
  a.Iterate();
  const std::string bytes = a.CheckpointBytes();
  PerimeterPpo b(TinyConfig("mean", 3)), c(TinyConfig("mean", 3));
  EXPECT_NE(b.ParameterChecksum(), a.ParameterChecksum());
  b.LoadCheckpointBytes(bytes);
  c.LoadCheckpointBytes(bytes);
  EXPECT_EQ(b.ParameterChecksum(), a.ParameterChecksum());
  EXPECT_EQ(b.env_steps(), a.env_steps());
  EXPECT_EQ(b.iteration(), 1);
  // Two trainers resumed from the same checkpoint continue identically.
  b.Iterate();
  c.Iterate();
  EXPECT_EQ(b.ParameterChecksum(), c.ParameterChecksum());
  EXPECT_EQ(b.EnvStateHash(), c.EnvStateHash());
}

TEST(PerimeterPpo, CheckpointWithAnotherEmbeddingIsAClearError) {
  PerimeterPpo mean(TinyConfig("mean"));
  PerimeterPpo attention(TinyConfig("attention"));
  const std::string msg =
      testing::ErrorOf([&] { attention.LoadCheckpointBytes(mean.CheckpointBytes()); });
  EXPECT_NE(msg.find("'mean' embedding but 'attention' was requested"), std::string::npos)
      << msg;
  EXPECT_THROW(attention.LoadCheckpointBytes("not a checkpoint"), Error);
  auto wider = TinyConfig("mean");
  wider.model.embedding.hidden = 48;
  PerimeterPpo w(wider);
  EXPECT_THROW(w.LoadCheckpointBytes(mean.CheckpointBytes()), Error);
}

TEST(LearnedPolicy, ConcatRefusesAnotherSwarmSizeAndSetEmbeddingsRun) {
  for (const std::string kind : {"concat", "mean", "attention"}) {
    PerimeterPpo p(TinyConfig(kind));
    LearnedPolicy policy(p.model());
    env::perimeter::PerimeterConfig same = p.config().env;
    EXPECT_NO_THROW(baselines::EvaluatePolicy(same, 1, 1, policy.AsPolicy()));
    auto bigger = same;
    bigger.num_defenders = 5;
    bigger.num_attackers = 7;
    if (kind == "concat") {
      const std::string msg = testing::ErrorOf(
          [&] { baselines::EvaluatePolicy(bigger, 1, 1, policy.AsPolicy()); });
      EXPECT_NE(msg.find("not quantity invariant"), std::string::npos) << msg;
    } else {
      const auto r = baselines::EvaluatePolicy(bigger, 1, 1, policy.AsPolicy());
      EXPECT_EQ(r.episodes, 1);
      EXPECT_TRUE(std::isfinite(r.mean_team_reward));
    }
  }
}

TEST(LearnedPolicy, SampledExecutionIsSeededAndDiffersFromTheMean) {
  PerimeterPpo p(TinyConfig("mean"));
  env::perimeter::PerimeterArena arena(p.config().env);
  Rng rng(1);
  arena.Reset(rng);
  float mu[4], s1[4], s2[4];
  LearnedPolicy(p.model()).Act(arena, mu);
  LearnedPolicy(p.model(), true, 5).Act(arena, s1);
  LearnedPolicy(p.model(), true, 5).Act(arena, s2);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(s1[i], s2[i]);
  double diff = 0;
  for (int i = 0; i < 4; ++i) diff += std::abs(s1[i] - mu[i]);
  EXPECT_GT(diff, 1e-3);
}

TEST(Train, WritesRunDirectoryRefusesOverwriteAndResumes) {
  testing::TempDir dir;
  auto c = TinyConfig("attention");
  c.run.total_env_steps = 2 * 16 * 32;
  c.run.log_interval_env_steps = 16 * 32;
  const auto out = dir.path() / "run";
  const auto s = Train(c, out, /*resume=*/false, "test", /*progress=*/false);
  EXPECT_EQ(s.env_steps, 2 * 16 * 32);
  EXPECT_TRUE(std::filesystem::exists(out / "checkpoints" / "latest.ckpt"));
  EXPECT_TRUE(std::filesystem::exists(out / "config.toml"));
  auto table = io::ReadMetricsCsv(out / "metrics.csv");
  EXPECT_EQ(table.columns, MetricColumns());
  EXPECT_EQ(table.rows.size(), 2u);
  const auto info = ReadCheckpointInfo(out / "checkpoints" / "latest.ckpt");
  EXPECT_EQ(info.embedding, "attention");
  EXPECT_EQ(info.env_steps, 2 * 16 * 32);
  // The stored config is the resolved one and parses back.
  const auto back = config::FromString<TrainConfig>(info.config_toml);
  EXPECT_EQ(back.env.num_defenders, 2);

  EXPECT_THROW(Train(c, out, false, "test", false), Error);  // would overwrite
  c.run.total_env_steps = 3 * 16 * 32;
  const auto r = Train(c, out, /*resume=*/true, "test", false);
  EXPECT_EQ(r.env_steps, 3 * 16 * 32);
  EXPECT_EQ(io::ReadMetricsCsv(out / "metrics.csv").rows.size(), 3u);
  auto other = c;
  other.model.embedding.kind = "mean";
  EXPECT_THROW(Train(other, out, true, "test", false), Error);
  EXPECT_THROW(Train(c, dir.path() / "nothing", true, "test", false), Error);

  auto [model, cfg] = LoadPolicyCheckpoint(out / "checkpoints" / "latest.ckpt");
  EXPECT_EQ(model->embedding_kind(), "attention");
  EXPECT_EQ(cfg.run.total_env_steps, 3 * 16 * 32);
}

TEST(Train, BadConfigIsAClearError) {
  auto c = TinyConfig("mean");
  c.ppo.clip = 0;
  EXPECT_THROW(c.Validate(), Error);
  c = TinyConfig("mean");
  c.env.num_attackers = 0;
  EXPECT_THROW(PerimeterPpo p(c), Error);
  EXPECT_THROW(config::FromString<TrainConfig>("[model]\nembedding = \"lstm\"\n"), Error);
  EXPECT_THROW(config::FromString<TrainConfig>("[ppo]\nlearning_rat = 0.1\n"), Error);
  // A shared trunk with the (default) centralized critic names the key that fixes it.
  c = TinyConfig("mean");
  c.model.share_embedding = true;
  c.ppo.centralized_critic = true;
  const std::string msg = testing::ErrorOf([&] { PerimeterPpo p(c); });
  EXPECT_NE(msg.find("set ppo.centralized_critic = false"), std::string::npos) << msg;
  c.ppo.centralized_critic = false;
  EXPECT_NO_THROW(PerimeterPpo p(c));
}

// A short seeded run on a tiny 2 v 2 arena must clearly beat random defenders. The arena is
// shrunk (attackers spawn 8 m out, 1 m region, 0.75 m interdiction radius, 120-tick limit)
// so that random exploration finds interdictions within a few thousand episodes.
TEST(PerimeterPpo, TinyArenaLearnsToBeatRandom) {
  auto c = TinyConfig("attention", 11);
  c.env.spawn_distance_m = 8.0;
  c.env.region_radius_m = 1.0;
  c.env.interdiction_radius_m = 0.75;
  c.env.spawn_clearance_m = 2.0;
  c.env.max_ticks = 120;
  c.ppo.num_envs = 32;
  c.ppo.rollout_steps = 64;
  c.ppo.minibatch_size = 1024;
  c.run.total_env_steps = 120000;
  PerimeterPpo p(c);
  while (p.env_steps() < c.run.total_env_steps) p.Iterate();
  LearnedPolicy policy(p.model());
  const auto learned = baselines::EvaluatePolicy(c.env, 50, 99, policy.AsPolicy());
  const auto random =
      baselines::EvaluatePolicy(c.env, 50, 99, baselines::MakeBaselinePolicy("random", 5));
  std::printf("2v2 after %lld env steps: learned win %.2f reward %.1f; random win %.2f reward %.1f\n",
              static_cast<long long>(p.env_steps()), learned.win_rate, learned.mean_team_reward,
              random.win_rate, random.mean_team_reward);
  EXPECT_GT(learned.win_rate, random.win_rate + 0.3);
  EXPECT_GT(learned.mean_team_reward, random.mean_team_reward + 50);
}

}  // namespace
}  // namespace counterswarm::rl::ppo
