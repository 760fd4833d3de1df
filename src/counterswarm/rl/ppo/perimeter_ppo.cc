#include "counterswarm/rl/ppo/perimeter_ppo.h"

#include <cstring>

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

torch::Tensor CentralizedInput(const nn::SetBatch& obs, int64_t num_envs, int64_t defenders,
                               bool absolute_obs) {
  const int64_t s = obs.self.size(1);
  auto team_self = obs.self.reshape({num_envs, defenders, s}).mean(1);  // E × S
  const double slots = std::max<int64_t>(1, obs.foe_mask.size(1));
  auto live = (obs.foe_mask.sum(1) / slots).reshape({num_envs, defenders}).mean(1, true);
  // Attackers' distance to the region centre (scaled): own position + relative position.
  auto p = obs.foes.narrow(2, 0, 2);
  if (!absolute_obs) p = p + obs.self.narrow(1, 0, 2).unsqueeze(1);
  auto dist = p.norm(2, -1);                                       // B × O
  const auto dead = obs.foe_mask <= 0.5;
  auto nearest = std::get<0>(dist.masked_fill(dead, 1e3).min(1));  // B (1e3 = none live)
  nearest = torch::where(nearest > 999.0, torch::zeros_like(nearest), nearest);
  auto mean_dist = nn::MaskedMean(dist.unsqueeze(-1), obs.foe_mask).squeeze(-1);
  auto team_nearest = nearest.reshape({num_envs, defenders}).mean(1, true);
  auto team_mean = mean_dist.reshape({num_envs, defenders}).mean(1, true);
  return torch::cat({team_self, live, team_nearest, team_mean}, 1).repeat_interleave(defenders, 0);
}

nn::SetBatch RegionCentredSets(const nn::SetBatch& obs) {
  const auto own = obs.self.narrow(1, 0, 2).unsqueeze(1);  // B × 1 × 2: own position
  auto mates = obs.mates.clone();
  mates.narrow(2, 0, 2).add_(own);
  auto foes = obs.foes.clone();
  foes.narrow(2, 0, 2).add_(own);
  return {obs.self, mates * obs.mate_mask.unsqueeze(-1), obs.mate_mask,
          foes * obs.foe_mask.unsqueeze(-1), obs.foe_mask};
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
