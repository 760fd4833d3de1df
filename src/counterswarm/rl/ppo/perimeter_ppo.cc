#include "counterswarm/rl/ppo/perimeter_ppo.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/io/checkpoint.h"
#include "counterswarm/io/run_dir.h"

namespace counterswarm::rl::ppo {

namespace ep = env::perimeter;

void TrainConfig::Validate() const {
  run.Validate();
  env.Validate();
  model.Validate();
  ppo.Validate();
}

nn::SetDims DimsOf(const ep::PerimeterSpec& s) {
  return {s.self_dim, s.max_mates, s.mate_dim, s.max_foes, s.foe_dim};
}

int CentralizedDim(const ep::PerimeterSpec& spec) { return spec.self_dim + 3; }

// Both are data transforms of the observation (no gradient flows through them) and run once
// per rollout tick: plain loops over the contiguous buffers, not a chain of ~20 small
// libtorch ops, whose dispatch cost more than the rest of the tick's critic work.
torch::Tensor CentralizedInput(const nn::SetBatch& obs, int64_t num_envs, int64_t defenders,
                               bool absolute_obs) {
  const auto self_t = obs.self.contiguous(), foes_t = obs.foes.contiguous(),
             mask_t = obs.foe_mask.contiguous();
  const int64_t s = self_t.size(1), slots = mask_t.size(1), fd = foes_t.size(2);
  ThrowUnless(self_t.size(0) == num_envs * defenders,
              "CentralizedInput: {} rows, expected {} envs x {} defenders", self_t.size(0),
              num_envs, defenders);
  const float* self = self_t.data_ptr<float>();
  const float* foes = foes_t.data_ptr<float>();
  const float* mask = mask_t.data_ptr<float>();
  auto out = torch::empty({num_envs * defenders, s + 3});
  float* o = out.data_ptr<float>();
  const int64_t w = s + 3;
  const double inv_d = 1.0 / static_cast<double>(defenders);
  const double inv_slots = 1.0 / static_cast<double>(std::max<int64_t>(1, slots));
  std::vector<double> team(w);
  for (int64_t e = 0; e < num_envs; ++e) {
    std::fill(team.begin(), team.end(), 0.0);
    for (int64_t d = 0; d < defenders; ++d) {
      const int64_t r = e * defenders + d;
      const float* me = self + r * s;
      for (int64_t k = 0; k < s; ++k) team[k] += me[k];
      // Attackers' distance to the region centre (scaled): own position + relative position.
      const float ox = absolute_obs ? 0.f : me[0], oy = absolute_obs ? 0.f : me[1];
      double live = 0, sum_dist = 0;
      float nearest = 1e3f;  // none live
      for (int64_t j = 0; j < slots; ++j) {
        if (mask[r * slots + j] <= 0.5f) continue;
        const float* f = foes + (r * slots + j) * fd;
        const float dist = std::hypot(f[0] + ox, f[1] + oy);
        live += 1;
        sum_dist += dist;
        nearest = std::min(nearest, dist);
      }
      team[s] += live * inv_slots;
      team[s + 1] += nearest > 999.f ? 0.0 : nearest;
      team[s + 2] += sum_dist / std::max(1.0, live);
    }
    for (int64_t d = 0; d < defenders; ++d) {
      float* row = o + (e * defenders + d) * w;
      for (int64_t k = 0; k < w; ++k) row[k] = static_cast<float>(team[k] * inv_d);
    }
  }
  return out;
}

nn::SetBatch RegionCentredSets(const nn::SetBatch& obs) {
  const auto self_t = obs.self.contiguous();
  const float* self = self_t.data_ptr<float>();
  const int64_t s = self_t.size(1);
  // Entries shifted by the observer's position, padding zeroed.
  auto centred = [&](const torch::Tensor& set, const torch::Tensor& mask) {
    const auto in_t = set.contiguous(), mask_t = mask.contiguous();
    const int64_t rows = in_t.size(0), slots = in_t.size(1), dim = in_t.size(2);
    auto out = torch::empty_like(in_t);
    const float* in = in_t.data_ptr<float>();
    const float* m = mask_t.data_ptr<float>();
    float* o = out.data_ptr<float>();
    for (int64_t r = 0; r < rows; ++r) {
      for (int64_t j = 0; j < slots; ++j) {
        const float keep = m[r * slots + j];
        const float* x = in + (r * slots + j) * dim;
        float* y = o + (r * slots + j) * dim;
        for (int64_t c = 0; c < dim; ++c) y[c] = (x[c] + (c < 2 ? self[r * s + c] : 0.f)) * keep;
      }
    }
    return out;
  };
  return {obs.self, centred(obs.mates, obs.mate_mask), obs.mate_mask,
          centred(obs.foes, obs.foe_mask), obs.foe_mask};
}

PpoEnvAdapter PerimeterAdapter(const ep::PerimeterConfig& env) {
  PpoEnvAdapter a;
  a.critic_extra_dim = CentralizedDim(ep::MakeSpec(env));
  const bool absolute = env.observation.absolute;
  a.critic_input = [absolute](const nn::SetBatch& obs, int64_t envs, int64_t agents) {
    return CentralizedInput(obs, envs, agents, absolute);
  };
  if (!absolute) a.critic_sets = RegionCentredSets;
  return a;
}

namespace {

PpoSetup SetupOf(const TrainConfig& c) {
  c.Validate();
  PpoSetup s;
  s.run = c.run;
  s.model = c.model;
  s.ppo = c.ppo;
  s.config_toml = config::ToTomlString(c);
  const ep::PerimeterConfig env = c.env;
  const int num_envs = c.ppo.num_envs;
  s.make_batch = [env, num_envs](uint64_t seed, ThreadPool* pool) {
    return ep::MakePerimeterBatch(env, num_envs, seed, pool);
  };
  s.adapter = PerimeterAdapter(c.env);
  return s;
}

}  // namespace

PerimeterPpo::PerimeterPpo(const TrainConfig& config) : Ppo(SetupOf(config)), config_(config) {}

// ------------------------------------------------------------------ checkpoints

std::pair<nn::ActorCritic, TrainConfig> LoadPolicyCheckpoint(const std::filesystem::path& path) {
  const io::Checkpoint ckpt = io::ReadCheckpoint(path, "ppo");
  const std::string& archive = PpoSection(ckpt, path.string());
  const CheckpointInfo info = ReadCheckpointInfo(path);
  TrainConfig config = config::FromString<TrainConfig>(info.config_toml, path.string());
  // Checkpoints written before model.critic_embedding existed had a critic of the actor's
  // kind; their stored config lacks the key, whose default is now "mean".
  if (info.config_toml.find("critic_embedding") == std::string::npos) {
    config.model.critic_embedding = "same";
  }
  const auto spec = ep::MakeSpec(config.env);
  const int extra = config.ppo.centralized_critic ? CentralizedDim(spec) : 0;
  auto model = LoadModel(archive, config.model, DimsOf(spec), spec.action_dim, extra,
                         PerimeterAdapter(config.env).critic_sets, path.string());
  return {model, config};
}

// ------------------------------------------------------------------ execution

void LearnedPolicy::Act(const ep::PerimeterArena& arena, float* actions) {
  const ep::PerimeterSpec& s = arena.spec();
  if (spec_.obs.empty() || s.num_defenders != shape_.num_defenders ||
      s.max_mates != shape_.max_mates || s.mate_dim != shape_.mate_dim ||
      s.max_foes != shape_.max_foes) {
    shape_ = s;
    spec_ = ep::MakeEnvSpec(arena.config());
  }
  const auto& f = policy_.Observations(spec_, spec_.agents_per_env);
  arena.WriteObservation({f[ep::kSelf], f[ep::kMates], f[ep::kMateMask], f[ep::kFoes],
                          f[ep::kFoeMask]});
  const std::span<float> out(actions, static_cast<size_t>(s.num_defenders) * s.action_dim);
  if (stochastic_) {
    policy_.Sample(out, rng_);
  } else {
    policy_.Act(out);
  }
}

ep::PerimeterPolicy LearnedPolicy::AsPolicy() {
  return [this](const ep::PerimeterArena& arena, float* actions) { Act(arena, actions); };
}

// ------------------------------------------------------------------ training loop

namespace {

rl::TrainerOptions TrainerOptionsFor(const TrainConfig& config, bool show_progress) {
  return PpoTrainerOptions(config.run, fmt::format("perimeter train {}", config.model.embedding.kind),
                           {"interdictions"}, show_progress);
}

}  // namespace

std::vector<std::string> MetricColumns() {
  TrainConfig defaults;
  return rl::TrainerColumns(TrainerOptionsFor(defaults, false),
                            {"policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction",
                             "explained_variance", "learning_rate"});
}

TrainSummary Train(const TrainConfig& config, const std::filesystem::path& out, bool resume,
                   const std::string& command_line, bool show_progress) {
  config.Validate();
  rl::CheckRunDirectory(out, resume);
  const rl::TrainerOptions options = TrainerOptionsFor(config, show_progress);
  PerimeterPpo ppo(config);
  return TrainPpoRun(ppo, options, config.run, config::ToTomlString(config),
                     {{"embedding", config.model.embedding.kind}}, out, resume, command_line);
}

}  // namespace counterswarm::rl::ppo
