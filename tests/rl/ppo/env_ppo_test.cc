// PPO on any env: the generic train config (env by name), the observation layout of a spec,
// and a short seeded run on a flat single-agent toy env (no sets: concat = an MLP) that
// must measurably learn.
#include "counterswarm/rl/ppo/env_ppo.h"

#include <cmath>

#include <gtest/gtest.h>

#include "support/temp_dir.h"
#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/io/metrics_csv.h"

namespace counterswarm::rl::ppo {
namespace {

// One agent on a line: obs "state" = [x, goal]; action = velocity in [-1, 1] (clipped);
// reward = -|x - goal| per tick; 20 ticks, then truncated. Start and goal from the rng.
class LineEnv final : public env::Env {
 public:
  LineEnv() {
    spec_.name = "line";
    spec_.agents_per_env = 1;
    spec_.teams = {"a"};
    spec_.team_of = {0};
    spec_.obs = {{"state", env::FieldKind::kVector, {2}, {}, {}, "m", "x, goal", "", ""}};
    spec_.action = {1, {-1}, {1}, "m/tick", "velocity"};
    spec_.dt_s = 1;
    spec_.max_ticks = 20;
    spec_.episode_stats = {"final_distance"};
  }
  const env::EnvSpec& spec() const override { return spec_; }
  void Reset(Rng& rng) override {
    x_ = static_cast<float>(rng.Uniform(-2, 2));
    goal_ = static_cast<float>(rng.Uniform(-2, 2));
    tick_ = 0;
    total_ = 0;
  }
  env::StepOutcome Step(std::span<const float> a) override {
    const float v = std::isfinite(a[0]) ? std::clamp(a[0], -1.f, 1.f) : 0.f;
    x_ += 0.25f * v;
    reward_[0] = -std::abs(x_ - goal_);
    total_ += reward_[0];
    ++tick_;
    env::StepOutcome o;
    o.truncated = tick_ >= spec_.max_ticks;
    return o;
  }
  std::span<const float> rewards() const override { return reward_; }
  void WriteObservation(const env::ObsView& out) const override {
    out[0][0] = x_;
    out[0][1] = goal_;
  }
  env::EpisodeStats Episode() const override {
    env::EpisodeStats s;
    s.team_reward = total_;
    s.length = tick_;
    s.extra[0] = std::abs(x_ - goal_);
    return s;
  }
  bool done() const override { return tick_ >= spec_.max_ticks; }
  uint64_t StateHash() const override { return static_cast<uint64_t>(tick_); }
  int64_t sanitized_actions() const override { return 0; }

 private:
  env::EnvSpec spec_;
  float x_ = 0, goal_ = 0;
  int tick_ = 0;
  double total_ = 0;
  std::vector<float> reward_ = {0.f};
};

PpoSetup LineSetup(uint64_t seed) {
  PpoSetup s;
  s.run.seed = seed;
  s.run.total_env_steps = 40 * 16 * 40;
  s.model.embedding.kind = "concat";
  s.model.critic_embedding = "same";
  s.model.embedding.hidden = 32;
  s.ppo.num_envs = 16;
  s.ppo.rollout_steps = 40;
  s.ppo.minibatch_size = 160;
  s.ppo.reward_scale = 0.1;
  s.ppo.learning_rate = 3e-3;
  s.config_toml = "[run]\n";
  s.make_batch = [](uint64_t batch_seed, ThreadPool* pool) {
    std::vector<std::unique_ptr<env::Env>> envs;
    for (int e = 0; e < 16; ++e) envs.push_back(std::make_unique<LineEnv>());
    return env::BatchedEnv(std::move(envs), batch_seed, pool);
  };
  return s;
}

double MeanFinalDistance(Ppo& ppo, int iterations) {
  double sum = 0;
  int n = 0;
  for (int i = 0; i < iterations; ++i) {
    ppo.Iterate();
    for (const auto& [t, e] : ppo.TakeFinishedEpisodes()) {
      sum += e.extra[0];
      ++n;
    }
  }
  return sum / n;
}

TEST(Ppo, ObsLayoutOfAFlatSpec) {
  LineEnv env;
  const ObsLayout l = ObsLayout::Of(env.spec());
  EXPECT_EQ(l.vector_fields, std::vector<int>{0});
  EXPECT_EQ(l.mates, -1);
  EXPECT_EQ(l.foes, -1);
  EXPECT_EQ(l.dims.self_dim, 2);
  EXPECT_EQ(l.dims.max_foes, 0);
  const ObsTensors o = ObsTensors::Zeros(3, env.spec());
  const nn::SetBatch b = o.Batch(l);
  EXPECT_EQ(b.self.sizes(), (std::vector<int64_t>{3, 2}));
  EXPECT_EQ(b.foes.sizes(), (std::vector<int64_t>{3, 0, 1}));
}

TEST(Ppo, AFlatEnvNeedsAConcatNetwork) {
  PpoSetup s = LineSetup(1);
  s.model.embedding.kind = "attention";
  try {
    Ppo p(s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has no set fields: use model.embedding = \"concat\""),
              std::string::npos)
        << e.what();
  }
}

TEST(Ppo, LearnsToReachTheGoalOnAFlatEnv) {
  // Random actions end ~1.3 m from the goal on average; after 40 iterations (25 600 env
  // steps) the policy must end clearly closer.
  Ppo ppo(LineSetup(3));
  const double before = MeanFinalDistance(ppo, 2);
  MeanFinalDistance(ppo, 36);
  const double after = MeanFinalDistance(ppo, 2);
  EXPECT_GT(before, 0.8);
  EXPECT_LT(after, 0.5 * before) << "before " << before << " after " << after;
}

TEST(EnvTrainConfig, NamesTheEnvAndRefusesBadOnes) {
  toml::table t = config::ParseToml("[env]\nname = \"perimeter\"\nnum_defenders = 3\n"
                                    "num_attackers = 2\n[run]\nseed = 4\n",
                                    "cfg.toml");
  const EnvTrainConfig c = LoadEnvTrainConfig(t, "cfg.toml");
  EXPECT_EQ(c.env_name, "perimeter");
  EXPECT_EQ(c.run.seed, 4u);
  EXPECT_EQ(c.model.embedding.kind, "attention");  // the perimeter has sets
  EXPECT_FALSE(c.env.contains("name"));
  const std::string resolved = c.ResolvedToml();
  EXPECT_NE(resolved.find("name = 'perimeter'"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("num_defenders = 3"), std::string::npos) << resolved;
  // Round trip: the resolved config reads back to the same env.
  EXPECT_EQ(LoadEnvTrainConfig(config::ParseToml(resolved, "r"), "r").env_name, "perimeter");

  auto error_of = [](const std::string& text) {
    try {
      LoadEnvTrainConfig(config::ParseToml(text, "x.toml"), "x.toml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("[run]\nseed = 1\n").find("needs [env] name"), std::string::npos);
  EXPECT_NE(error_of("[env]\nname = \"warp\"\n").find("unknown env 'warp'"), std::string::npos);
  EXPECT_NE(error_of("[env]\nname = \"perimeter\"\nnum_defendrs = 3\n").find("num_defendrs"),
            std::string::npos);
  EXPECT_NE(error_of("[env]\nname = \"perimeter\"\n[ppo]\nclip = 0\n").find("ppo.clip"),
            std::string::npos);
}

TEST(TrainEnv, TrainsResumesAndEvaluatesAPerimeterRunByName) {
  testing::TempDir dir;
  toml::table t = config::ParseToml(
      "[env]\nname = \"perimeter\"\nnum_defenders = 2\nnum_attackers = 2\n"
      "[run]\ntotal_env_steps = 256\nlog_interval_env_steps = 128\n"
      "[model]\nembedding = \"mean\"\nhidden = 16\nset_dim = 8\n"
      "[ppo]\nnum_envs = 4\nrollout_steps = 32\nminibatch_size = 64\n",
      "t");
  EnvTrainConfig c = LoadEnvTrainConfig(t, "t");
  const auto out = dir.path() / "run";
  const auto s = TrainEnv(c, out, false, "test", false);
  EXPECT_EQ(s.env_steps, 256);
  const auto table = io::ReadMetricsCsv(out / "metrics.csv");
  EXPECT_EQ(table.rows.size(), 2u);
  EXPECT_NO_THROW(table.Column("interdictions"));  // the env's episode statistic
  // meta.json says what ran the networks (a speed number depends on it).
  const auto meta = nlohmann::json::parse(io::ReadFile(out / "meta.json"));
  EXPECT_EQ(meta["backend"], "fused");
  EXPECT_GE(meta["learner_threads"].get<int>(), 1);
  EXPECT_EQ(meta["env_threads"], 1);
  c.run.total_env_steps = 384;
  EXPECT_EQ(TrainEnv(c, out, true, "test", false).env_steps, 384);
  Policy p = Policy::Load(out / "checkpoints" / "latest.ckpt");
  EXPECT_EQ(p.env_name(), "perimeter");
  const auto eps = EvaluateEnvPolicy(p, 5, 9);
  ASSERT_EQ(eps.size(), 5u);
  for (size_t k = 0; k < eps.size(); ++k) {
    EXPECT_EQ(eps[k].env, static_cast<int>(k));
    EXPECT_GT(eps[k].length, 0);
  }
  // Deterministic: the same seed gives the same episodes.
  const auto again = EvaluateEnvPolicy(p, 5, 9);
  for (size_t k = 0; k < eps.size(); ++k) EXPECT_EQ(eps[k].team_reward, again[k].team_reward);
}

}  // namespace
}  // namespace counterswarm::rl::ppo
