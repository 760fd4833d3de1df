// The inference-only Policy: the same actions as the trained actor-critic's mean, from a
// model and from the checkpoints of both train verbs; seeded sampling; buffers of its own
// per copy; clear errors.
#include "counterswarm/rl/ppo/policy.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "support/error_of.h"
#include "support/temp_dir.h"
#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/env/perimeter/perimeter_env.h"
#include "counterswarm/env/registry/env_registry.h"
#include "counterswarm/rl/ppo/env_ppo.h"
#include "counterswarm/rl/ppo/perimeter_ppo.h"

namespace counterswarm::rl::ppo {
namespace {

TrainConfig TinyPerimeter(const std::string& embedding) {
  TrainConfig c;
  c.env.num_defenders = 3;
  c.env.num_attackers = 2;
  c.model.embedding.kind = embedding;
  c.model.embedding.hidden = 16;
  c.model.embedding.set_dim = 8;
  c.ppo.num_envs = 4;
  c.ppo.rollout_steps = 16;
  c.ppo.minibatch_size = 64;
  c.run.torch_threads = 1;
  c.run.total_env_steps = 64;
  c.run.log_interval_env_steps = 64;
  return c;
}

// Fills the policy's buffers for `rows` agents with observations of a reset batch of `spec`'s
// env and returns the full model's mean actions on the same input.
std::vector<float> ModelMean(nn::ActorCritic& model, const env::EnvSpec& spec,
                             const std::vector<std::span<float>>& obs, int64_t rows) {
  ObsTensors t = ObsTensors::Zeros(rows, spec);
  for (size_t f = 0; f < obs.size(); ++f) {
    std::copy(obs[f].begin(), obs[f].end(), t.fields[f].data_ptr<float>());
  }
  torch::NoGradGuard no_grad;
  const auto mu = model->Mean(t.Batch(ObsLayout::Of(spec))).contiguous();
  return {mu.data_ptr<float>(), mu.data_ptr<float>() + mu.numel()};
}

// Random observations; masks are 0 or 1 as envs write them (a fractional mask would weigh
// elements in libtorch's masked mean, while the fused sets treat > 0.5 as present).
void FillRandom(const std::vector<std::span<float>>& obs, uint64_t seed,
                const env::EnvSpec* spec = nullptr) {
  Rng rng(seed);
  for (size_t f = 0; f < obs.size(); ++f) {
    const bool mask = spec && spec->obs[f].kind == env::FieldKind::kMask;
    for (float& x : obs[f]) {
      x = static_cast<float>(rng.Uniform(-1, 1));
      if (mask) x = x > -0.3f ? 1.f : 0.f;
    }
  }
}

// Equal within float rounding (the fused kernels sum in another order than libtorch).
void ExpectClose(const std::vector<float>& got, const std::vector<float>& want,
                 const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got[i], want[i], 1e-5f + 1e-5f * std::fabs(want[i])) << what << " value " << i;
  }
}

// Both backends act as the libtorch model's mean: bit for bit with model.backend = "torch",
// within float rounding with "fused" (and not bit for bit, so the fused path really ran).
TEST(Policy, ActsAsTheActorCriticMeanForEveryEmbeddingAndBackend) {
  for (const std::string backend : {"torch", "fused"}) {
    for (const std::string kind : {"concat", "mean", "attention"}) {
      auto c = TinyPerimeter(kind);
      c.model.backend = backend;
      c.model.embedding.hidden = 64;  // sums long enough to round differently
      PerimeterPpo ppo(c);
      nn::ActorCritic model = ppo.model();
      Policy policy(model);
      EXPECT_EQ(policy.backend(), backend);
      EXPECT_EQ(policy.embedding_kind(), kind);
      EXPECT_EQ(policy.action_dim(), 2);
      const env::EnvSpec spec = env::perimeter::MakeEnvSpec(ppo.config().env);
      const int64_t rows = 300;  // more than one fused chunk
      const auto& obs = policy.Observations(spec, rows);
      ASSERT_EQ(obs.size(), spec.obs.size());
      FillRandom(obs, 3, &spec);
      std::vector<float> a(rows * 2);
      policy.Act(a);
      const auto want = ModelMean(model, spec, obs, rows);
      if (backend == "torch") {
        EXPECT_EQ(a, want) << kind;
      } else {
        ExpectClose(a, want, kind);
        EXPECT_NE(a, want) << kind << ": bit for bit libtorch's, did the fused path run?";
      }
      // σ is the trained exp(log σ).
      const auto sigma = model->log_std().exp();
      ASSERT_EQ(policy.action_std().size(), 2u);
      EXPECT_FLOAT_EQ(policy.action_std()[1], sigma[1].item<float>());
    }
  }
}

// The fused path refuses what the libtorch embeddings refuse: concat on another swarm size,
// entries of another width.
TEST(Policy, FusedBackendRefusesMismatchedObservations) {
  PerimeterPpo concat(TinyPerimeter("concat"));
  Policy p(concat.model());
  ASSERT_EQ(p.backend(), "fused");
  auto bigger = concat.config().env;
  bigger.num_attackers = 5;
  p.Observations(env::perimeter::MakeEnvSpec(bigger), 3);
  std::vector<float> a(6);
  EXPECT_NE(testing::ErrorOf([&] { p.Act(a); }).find("not quantity invariant"),
            std::string::npos);
}

// Set embeddings run at other swarm sizes than trained, and the fused policy acts there as
// the libtorch one with the same weights (same seed: the same initialisation).
TEST(Policy, FusedBackendActsAtOtherSwarmSizesAsLibtorch) {
  for (const std::string kind : {"mean", "attention"}) {
    auto c = TinyPerimeter(kind);
    PerimeterPpo fused_ppo(c);
    c.model.backend = "torch";
    PerimeterPpo torch_ppo(c);
    Policy f(fused_ppo.model()), t(torch_ppo.model());
    ASSERT_EQ(f.backend(), "fused");
    ASSERT_EQ(t.backend(), "torch");
    // 300 attackers: beyond the fused attention's 256 slots, where it falls back to libtorch.
    for (const auto& [defenders, attackers] :
         {std::pair{3, 2}, std::pair{8, 12}, std::pair{2, 1}, std::pair{4, 300}}) {
      auto env = c.env;
      env.num_defenders = defenders;
      env.num_attackers = attackers;
      const env::EnvSpec spec = env::perimeter::MakeEnvSpec(env);
      const int64_t rows = 40;
      const auto& fo = f.Observations(spec, rows);
      const auto& to = t.Observations(spec, rows);
      FillRandom(fo, 8, &spec);
      FillRandom(to, 8, &spec);
      std::vector<float> af(rows * 2), at(rows * 2);
      f.Act(af);
      t.Act(at);
      ExpectClose(af, at, kind + " at " + std::to_string(defenders) + "v" +
                              std::to_string(attackers));
    }
  }
}

TEST(Policy, SamplingIsSeededAndScaledBySigma) {
  PerimeterPpo ppo(TinyPerimeter("mean"));
  Policy policy(ppo.model());
  const env::EnvSpec spec = env::perimeter::MakeEnvSpec(ppo.config().env);
  FillRandom(policy.Observations(spec, 3), 4);
  std::vector<float> mu(6), s1(6), s2(6), s3(6);
  policy.Act(mu);
  Rng a(9), b(9), c(10);
  policy.Sample(s1, a);
  policy.Sample(s2, b);
  policy.Sample(s3, c);
  EXPECT_EQ(s1, s2);
  EXPECT_NE(s1, s3);
  // The noise is σ·ε with ε from the same stream, in row-major order.
  Rng replay(9);
  for (size_t i = 0; i < mu.size(); ++i) {
    const float eps = static_cast<float>(replay.Normal());
    EXPECT_FLOAT_EQ(s1[i], mu[i] + policy.action_std()[i % 2] * eps) << i;
  }
}

TEST(Policy, CopiesShareParametersButNotBuffers) {
  PerimeterPpo ppo(TinyPerimeter("attention"));
  Policy a(ppo.model());
  const env::EnvSpec spec = env::perimeter::MakeEnvSpec(ppo.config().env);
  FillRandom(a.Observations(spec, 3), 5);
  std::vector<float> before(6), after(6), other(6);
  a.Act(before);
  Policy b = a;
  FillRandom(b.Observations(spec, 3), 6);  // must not touch a's buffers
  a.Act(after);
  b.Act(other);
  EXPECT_EQ(before, after);
  EXPECT_NE(before, other);
}

TEST(Policy, ClearErrorsForMisuse) {
  PerimeterPpo ppo(TinyPerimeter("mean"));
  Policy p(ppo.model());
  std::vector<float> a(6);
  EXPECT_NE(testing::ErrorOf([&] { p.Act(a); }).find("call Observations first"),
            std::string::npos);
  p.Observations(env::perimeter::MakeEnvSpec(ppo.config().env), 3);
  std::vector<float> wrong(5);
  EXPECT_NE(testing::ErrorOf([&] { p.Act(wrong); }).find("6 action values expected"),
            std::string::npos);
  EXPECT_NE(testing::ErrorOf([&] { EvaluateEnvPolicy(p, 1, 1); }).find("names no env"),
            std::string::npos);
  testing::TempDir dir;
  EXPECT_THROW(Policy::Load(dir.path() / "missing.ckpt"), Error);
}

// Both train verbs' checkpoints load, name their env and act as the saved model does.
TEST(Policy, LoadsPerimeterTrainAndTrainEnvCheckpoints) {
  testing::TempDir dir;
  const TrainConfig pc = TinyPerimeter("attention");
  Train(pc, dir.path() / "perimeter", false, "test", false);
  const auto ckpt = dir.path() / "perimeter" / "checkpoints" / "latest.ckpt";
  Policy p = Policy::Load(ckpt);
  EXPECT_EQ(p.env_name(), "perimeter");
  EXPECT_EQ(p.embedding_kind(), "attention");
  EXPECT_EQ(p.trained_spec().agents_per_env, 3);
  auto [model, config] = LoadPolicyCheckpoint(ckpt);
  const auto& obs = p.Observations(p.trained_spec(), 3);
  FillRandom(obs, 7, &p.trained_spec());
  std::vector<float> a(6);
  p.Act(a);
  ExpectClose(a, ModelMean(model, p.trained_spec(), obs, 3), "loaded");
  // Its env table rebuilds the trained env.
  EXPECT_EQ(env::FindEnv("perimeter").make(p.env_config(), "t")->spec().Card(),
            p.trained_spec().Card());

  const toml::table t = config::ParseToml(
      "[env]\nname = \"flight\"\n"
      "[run]\ntotal_env_steps = 64\nlog_interval_env_steps = 64\n"
      "[model]\nhidden = 16\n"
      "[ppo]\nnum_envs = 4\nrollout_steps = 16\nminibatch_size = 32\n",
      "t");
  TrainEnv(LoadEnvTrainConfig(t, "t"), dir.path() / "flight", false, "test", false);
  Policy f = Policy::Load(dir.path() / "flight" / "checkpoints" / "latest.ckpt");
  EXPECT_EQ(f.env_name(), "flight");
  EXPECT_EQ(f.embedding_kind(), "concat");
  EXPECT_EQ(f.action_dim(), 4);
  const auto eps = EvaluateEnvPolicy(f, 3, 1);
  ASSERT_EQ(eps.size(), 3u);
  for (const auto& e : eps) EXPECT_GT(e.length, 0);
}

}  // namespace
}  // namespace counterswarm::rl::ppo
