#include "counterswarm/rl/ppo/perimeter_ppo.h"

#include <dlfcn.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/common/progress.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/io/metrics_csv.h"
#include "counterswarm/io/run_dir.h"

namespace counterswarm::rl::ppo {

namespace ep = env::perimeter;

namespace {

constexpr int64_t kCheckpointFormat = 1;

double Seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

// OpenBLAS (libblas.so.3 under libtorch) keeps its own thread pool that
// torch::set_num_threads does not control; pin it too so "1 torch thread" means 1 core.
void SetBlasThreads(int n) {
  using Fn = void (*)(int);
  if (auto fn = reinterpret_cast<Fn>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) fn(n);
}

// libtorch allocates and frees the minibatch temporaries (a few hundred KB to MB) every
// step; above glibc's default mmap threshold each one is a fresh mmap + page faults + munmap.
// Keeping them on the heap cut the system time of a training run ~8x and the wall time ~2x
// on the 2-core box (docs/ppo.md). Process-wide, set once, harmless for other code.
void TuneMalloc() {
  static const bool once = [] {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum on 64-bit
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    return true;
  }();
  (void)once;
}

}  // namespace

// ------------------------------------------------------------------ configs

void PpoConfig::Validate() const {
  ThrowUnless(num_envs >= 1, "ppo.num_envs must be >= 1, got {}", num_envs);
  ThrowUnless(rollout_steps >= 1, "ppo.rollout_steps must be >= 1, got {}", rollout_steps);
  ThrowUnless(epochs >= 1, "ppo.epochs must be >= 1, got {}", epochs);
  ThrowUnless(minibatch_size >= 1, "ppo.minibatch_size must be >= 1, got {}", minibatch_size);
  ThrowUnless(gamma > 0 && gamma <= 1, "ppo.gamma must be in (0, 1], got {}", gamma);
  ThrowUnless(gae_lambda >= 0 && gae_lambda <= 1, "ppo.gae_lambda must be in [0, 1], got {}",
              gae_lambda);
  ThrowUnless(clip > 0 && clip < 1, "ppo.clip must be in (0, 1), got {}", clip);
  ThrowUnless(value_clip >= 0, "ppo.value_clip must be >= 0 (0 = off), got {}", value_clip);
  ThrowUnless(value_coef >= 0, "ppo.value_coef must be >= 0, got {}", value_coef);
  ThrowUnless(entropy_coef >= 0, "ppo.entropy_coef must be >= 0, got {}", entropy_coef);
  ThrowUnless(learning_rate > 0 && learning_rate < 1, "ppo.learning_rate must be in (0, 1), got {}",
              learning_rate);
  ThrowUnless(adam_eps > 0, "ppo.adam_eps must be > 0, got {}", adam_eps);
  ThrowUnless(max_grad_norm > 0, "ppo.max_grad_norm must be > 0, got {}", max_grad_norm);
  ThrowUnless(reward_scale > 0, "ppo.reward_scale must be > 0, got {}", reward_scale);
}

void RunConfig::Validate() const {
  ThrowUnless(total_env_steps >= 1, "run.total_env_steps must be >= 1, got {}", total_env_steps);
  ThrowUnless(log_interval_env_steps >= 1, "run.log_interval_env_steps must be >= 1, got {}",
              log_interval_env_steps);
  ThrowUnless(checkpoint_interval_env_steps >= 1,
              "run.checkpoint_interval_env_steps must be >= 1, got {}",
              checkpoint_interval_env_steps);
  ThrowUnless(metrics_window_env_steps >= 1, "run.metrics_window_env_steps must be >= 1, got {}",
              metrics_window_env_steps);
  ThrowUnless(torch_threads >= 1 && torch_threads <= 256,
              "run.torch_threads must be in [1, 256], got {}", torch_threads);
  ThrowUnless(env_threads >= 1 && env_threads <= 256, "run.env_threads must be in [1, 256], got {}",
              env_threads);
}

void TrainConfig::Validate() const {
  run.Validate();
  env.Validate();
  model.Validate();
  ppo.Validate();
}

nn::SetDims DimsOf(const ep::PerimeterSpec& s) {
  return {s.self_dim, s.max_mates, s.mate_dim, s.max_foes, s.foe_dim};
}

ObsTensors ObsTensors::Zeros(int64_t rows, const ep::PerimeterSpec& s) {
  const auto f = torch::TensorOptions().dtype(torch::kFloat32);
  return {torch::zeros({rows, s.self_dim}, f), torch::zeros({rows, s.max_mates, s.mate_dim}, f),
          torch::zeros({rows, s.max_mates}, f), torch::zeros({rows, s.max_foes, s.foe_dim}, f),
          torch::zeros({rows, s.max_foes}, f)};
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

// ------------------------------------------------------------------ trainer

PerimeterPpo::PerimeterPpo(const TrainConfig& config) : config_(config) {
  config_.Validate();
  TuneMalloc();
  torch::set_num_threads(config_.run.torch_threads);
  SetBlasThreads(config_.run.torch_threads);
  torch::manual_seed(config_.run.seed);  // parameter init
  spec_ = ep::MakeSpec(config_.env);
  num_envs_ = config_.ppo.num_envs;
  defenders_ = spec_.num_defenders;
  rows_ = num_envs_ * defenders_;
  if (config_.run.env_threads > 1) pool_ = std::make_unique<ThreadPool>(config_.run.env_threads);
  batch_ = std::make_unique<ep::PerimeterBatch>(config_.env, static_cast<int>(num_envs_),
                                                config_.run.seed, pool_.get());
  const int extra = config_.ppo.centralized_critic ? CentralizedDim(spec_) : 0;
  model_ = nn::ActorCritic(config_.model, DimsOf(spec_), spec_.action_dim, extra);
  model_->set_relative_obs(!config_.env.observation.absolute);
  optimizer_ = std::make_unique<torch::optim::Adam>(
      model_->parameters(),
      torch::optim::AdamOptions(config_.ppo.learning_rate).eps(config_.ppo.adam_eps));
  rng_.Seed(config_.run.seed, 0x5050'0000ull);

  obs_ = ObsTensors::Zeros(rows_, spec_);
  final_obs_ = ObsTensors::Zeros(rows_, spec_);
  reward_ = torch::zeros({rows_});
  terminated_.assign(num_envs_, 0);
  truncated_.assign(num_envs_, 0);
  noise_.assign(rows_ * spec_.action_dim, 0.f);

  const int64_t t = config_.ppo.rollout_steps;
  const auto f = torch::TensorOptions().dtype(torch::kFloat32);
  store_obs_ = {torch::zeros({t, rows_, spec_.self_dim}, f),
                torch::zeros({t, rows_, spec_.max_mates, spec_.mate_dim}, f),
                torch::zeros({t, rows_, spec_.max_mates}, f),
                torch::zeros({t, rows_, spec_.max_foes, spec_.foe_dim}, f),
                torch::zeros({t, rows_, spec_.max_foes}, f)};
  if (extra > 0) store_extra_ = torch::zeros({t, rows_, extra}, f);
  store_action_ = torch::zeros({t, rows_, spec_.action_dim}, f);
  store_logp_ = torch::zeros({t, rows_}, f);
  store_value_ = torch::zeros({t, rows_}, f);
  store_reward_ = torch::zeros({t, rows_}, f);
  store_done_ = torch::zeros({t, rows_}, f);
  last_value_ = torch::zeros({rows_}, f);

  batch_->Reset(Buffers());
}

ep::PerimeterBuffers PerimeterPpo::Buffers() {
  ep::PerimeterBuffers b;
  b.self = obs_.self.data_ptr<float>();
  b.mates = obs_.mates.data_ptr<float>();
  b.mate_mask = obs_.mate_mask.data_ptr<float>();
  b.foes = obs_.foes.data_ptr<float>();
  b.foe_mask = obs_.foe_mask.data_ptr<float>();
  b.reward = reward_.data_ptr<float>();
  b.terminated = terminated_.data();
  b.truncated = truncated_.data();
  b.final_self = final_obs_.self.data_ptr<float>();
  b.final_mates = final_obs_.mates.data_ptr<float>();
  b.final_mate_mask = final_obs_.mate_mask.data_ptr<float>();
  b.final_foes = final_obs_.foes.data_ptr<float>();
  b.final_foe_mask = final_obs_.foe_mask.data_ptr<float>();
  return b;
}

IterationStats PerimeterPpo::Iterate() {
  IterationStats stats;
  auto t0 = std::chrono::steady_clock::now();
  CollectRollout(&stats);
  stats.rollout_seconds = Seconds(t0);
  auto t1 = std::chrono::steady_clock::now();
  Update(&stats);
  stats.update_seconds = Seconds(t1);
  ++iteration_;
  return stats;
}

void PerimeterPpo::CollectRollout(IterationStats* stats) {
  torch::NoGradGuard no_grad;
  const auto& p = config_.ppo;
  const int64_t steps = p.rollout_steps;
  const int64_t a_dim = spec_.action_dim;
  const bool central = p.centralized_critic;
  const auto sigma = model_->log_std().exp().unsqueeze(0);  // 1 × A
  const auto buffers = Buffers();
  auto noise = torch::from_blob(noise_.data(), {rows_, a_dim}, torch::kFloat32);
  std::vector<int64_t> trunc_rows;
  trunc_rows.reserve(rows_);
  std::vector<float> done_row(rows_, 0.f);

  for (int64_t t = 0; t < steps; ++t) {
    // Store s_t, act on it.
    store_obs_.self[t].copy_(obs_.self);
    store_obs_.mates[t].copy_(obs_.mates);
    store_obs_.mate_mask[t].copy_(obs_.mate_mask);
    store_obs_.foes[t].copy_(obs_.foes);
    store_obs_.foe_mask[t].copy_(obs_.foe_mask);
    const auto batch = obs_.Batch();
    torch::Tensor extra;
    if (central) {
      extra = CentralizedInput(batch, num_envs_, defenders_, config_.env.observation.absolute);
      store_extra_[t].copy_(extra);
    }
    auto [mean, value] = model_->MeanAndValue(batch, extra);
    for (auto& x : noise_) x = static_cast<float>(rng_.Normal());
    auto action = (mean + noise * sigma).contiguous();
    store_action_[t].copy_(action);
    store_logp_[t].copy_(model_->LogProb(mean, action));
    store_value_[t].copy_(value);

    batch_->Step(action.data_ptr<float>(), buffers);

    // Rewards (scaled), done flags, and the bootstrap of truncated episodes.
    auto r = store_reward_[t];
    r.copy_(reward_);
    r.mul_(p.reward_scale);
    trunc_rows.clear();
    for (int64_t e = 0; e < num_envs_; ++e) {
      const bool done = terminated_[e] || truncated_[e];
      for (int64_t d = 0; d < defenders_; ++d) done_row[e * defenders_ + d] = done ? 1.f : 0.f;
      if (truncated_[e] && !terminated_[e] && p.bootstrap_truncated) {
        for (int64_t d = 0; d < defenders_; ++d) trunc_rows.push_back(e * defenders_ + d);
      }
    }
    store_done_[t].copy_(torch::from_blob(done_row.data(), {rows_}, torch::kFloat32));
    if (!trunc_rows.empty()) {
      auto idx = torch::from_blob(trunc_rows.data(), {static_cast<int64_t>(trunc_rows.size())},
                                  torch::kInt64)
                     .clone();
      const auto fb = final_obs_.Batch().Index(idx);
      torch::Tensor fextra;
      if (central) {
        fextra = CentralizedInput(fb, static_cast<int64_t>(trunc_rows.size()) / defenders_,
                                  defenders_, config_.env.observation.absolute);
      }
      r.index_add_(0, idx, model_->Value(fb, fextra) * p.gamma);
    }
    const int64_t now = env_steps_ + (t + 1) * num_envs_;
    for (auto& ep_stats : batch_->TakeFinishedEpisodes()) {
      finished_.emplace_back(now, ep_stats);
      ++episodes_;
    }
  }
  {
    const auto batch = obs_.Batch();
    torch::Tensor extra;
    if (central) extra = CentralizedInput(batch, num_envs_, defenders_, config_.env.observation.absolute);
    last_value_.copy_(model_->Value(batch, extra));
  }
  stats->env_steps = steps * num_envs_;
  stats->agent_steps = steps * rows_;
  env_steps_ += stats->env_steps;
  agent_steps_ += stats->agent_steps;
}

void PerimeterPpo::Update(IterationStats* stats) {
  const auto& p = config_.ppo;
  const int64_t steps = p.rollout_steps;
  const int64_t total = steps * rows_;

  // Advantages and value targets.
  auto adv = torch::empty({total});
  auto ret = torch::empty({total});
  ComputeGae(store_reward_.data_ptr<float>(), store_value_.data_ptr<float>(),
             store_done_.data_ptr<float>(), last_value_.data_ptr<float>(), steps, rows_, p.gamma,
             p.gae_lambda, adv.data_ptr<float>(), ret.data_ptr<float>());

  const nn::SetBatch flat{store_obs_.self.view({total, spec_.self_dim}),
                          store_obs_.mates.view({total, spec_.max_mates, spec_.mate_dim}),
                          store_obs_.mate_mask.view({total, spec_.max_mates}),
                          store_obs_.foes.view({total, spec_.max_foes, spec_.foe_dim}),
                          store_obs_.foe_mask.view({total, spec_.max_foes})};
  const bool central = p.centralized_critic;
  const auto extra_flat = central ? store_extra_.view({total, -1}) : torch::Tensor();
  const auto act_flat = store_action_.view({total, spec_.action_dim});
  const auto logp_flat = store_logp_.view({total});
  const auto value_flat = store_value_.view({total});
  {
    // Explained variance of the rollout values (before the update).
    const double var_ret = ret.var().item<double>();
    stats->explained_variance =
        var_ret > 0 ? 1.0 - (ret - value_flat).var().item<double>() / var_ret : 0.0;
  }

  // Linear step-size decay to 10% over the run.
  double lr = p.learning_rate;
  if (p.lr_decay) {
    const double progress = std::min(
        1.0, static_cast<double>(env_steps_) / static_cast<double>(config_.run.total_env_steps));
    lr = p.learning_rate * (1.0 - 0.9 * progress);
  }
  for (auto& group : optimizer_->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }
  stats->learning_rate = lr;

  const PpoLossOptions loss_options{p.clip, p.value_clip, p.value_coef, p.entropy_coef};
  const int64_t num_mb = std::max<int64_t>(1, (total + p.minibatch_size / 2) / p.minibatch_size);
  std::vector<int64_t> perm(total);
  double sum_pl = 0, sum_vl = 0, sum_ent = 0, sum_kl = 0, sum_cf = 0;
  int64_t count = 0;
  for (int epoch = 0; epoch < p.epochs; ++epoch) {
    for (int64_t i = 0; i < total; ++i) perm[i] = i;
    for (int64_t i = total - 1; i > 0; --i) {
      const int64_t j = static_cast<int64_t>(rng_.UniformInt(static_cast<uint64_t>(i + 1)));
      std::swap(perm[i], perm[j]);
    }
    for (int64_t m = 0; m < num_mb; ++m) {
      const int64_t begin = m * total / num_mb, end = (m + 1) * total / num_mb;
      auto idx = torch::from_blob(perm.data() + begin, {end - begin}, torch::kInt64).clone();
      const auto mb = flat.Index(idx);
      const auto mb_extra = central ? extra_flat.index_select(0, idx) : torch::Tensor();
      auto mb_adv = adv.index_select(0, idx);
      if (p.normalize_advantages) mb_adv = NormalizeAdvantages(mb_adv);
      auto [mean, value] = model_->MeanAndValue(mb, mb_extra);
      const auto new_logp = model_->LogProb(mean, act_flat.index_select(0, idx));
      const auto loss =
          PpoLossTerms(new_logp, logp_flat.index_select(0, idx), mb_adv, value,
                       value_flat.index_select(0, idx), ret.index_select(0, idx),
                       model_->Entropy(), loss_options);
      optimizer_->zero_grad();
      loss.total.backward();
      torch::nn::utils::clip_grad_norm_(model_->parameters(), p.max_grad_norm);
      optimizer_->step();
      sum_pl += loss.policy.item<double>();
      sum_vl += loss.value.item<double>();
      sum_ent += loss.entropy.item<double>();
      sum_kl += loss.approx_kl;
      sum_cf += loss.clip_fraction;
      ++count;
    }
  }
  stats->policy_loss = sum_pl / count;
  stats->value_loss = sum_vl / count;
  stats->entropy = sum_ent / count;
  stats->approx_kl = sum_kl / count;
  stats->clip_fraction = sum_cf / count;
}

std::vector<std::pair<int64_t, ep::EpisodeStats>> PerimeterPpo::TakeFinishedEpisodes() {
  auto out = std::move(finished_);
  finished_.clear();
  return out;
}

double PerimeterPpo::ParameterChecksum() const {
  torch::NoGradGuard no_grad;
  double sum = 0;
  int64_t k = 1;
  for (const auto& param : model_->parameters()) {
    sum += (param.to(torch::kFloat64).flatten() *
            torch::arange(1, param.numel() + 1, torch::kFloat64).mul_(1e-3 * double(k++)).sin())
               .sum()
               .item<double>();
  }
  return sum;
}

// ------------------------------------------------------------------ checkpoints

namespace {

void WriteInt(torch::serialize::OutputArchive& ar, const std::string& key, int64_t v) {
  ar.write(key, c10::IValue(v));
}
int64_t ReadInt(torch::serialize::InputArchive& ar, const std::string& key) {
  c10::IValue v;
  ThrowUnless(ar.try_read(key, v) && v.isInt(), "checkpoint lacks '{}'", key);
  return v.toInt();
}
std::string ReadString(torch::serialize::InputArchive& ar, const std::string& key) {
  c10::IValue v;
  ThrowUnless(ar.try_read(key, v) && v.isString(), "checkpoint lacks '{}'", key);
  return v.toStringRef();
}
double ReadDouble(torch::serialize::InputArchive& ar, const std::string& key) {
  c10::IValue v;
  ThrowUnless(ar.try_read(key, v) && v.isDouble(), "checkpoint lacks '{}'", key);
  return v.toDouble();
}

void LoadArchive(torch::serialize::InputArchive* ar, const std::string& bytes,
                 const std::string& what) {
  try {
    std::istringstream is(bytes);
    ar->load_from(is);
  } catch (const c10::Error& e) {
    throw Error(fmt::format("{} is not a counterswarm PPO checkpoint (torch: {})", what,
                            std::string(e.what_without_backtrace()).substr(0, 200)));
  }
}

CheckpointInfo ReadInfo(torch::serialize::InputArchive& ar, const std::string& what) {
  c10::IValue format;
  ThrowUnless(ar.try_read("format_version", format) && format.isInt(),
              "{} is not a counterswarm PPO checkpoint (no format_version)", what);
  ThrowUnless(format.toInt() == kCheckpointFormat,
              "{} has checkpoint format {}, this build reads format {}", what, format.toInt(),
              kCheckpointFormat);
  CheckpointInfo info;
  info.embedding = ReadString(ar, "embedding");
  info.config_toml = ReadString(ar, "config_toml");
  info.env_steps = ReadInt(ar, "env_steps");
  info.agent_steps = ReadInt(ar, "agent_steps");
  info.iteration = ReadInt(ar, "iteration");
  info.episodes = ReadInt(ar, "episodes");
  info.wall_seconds = ReadDouble(ar, "wall_seconds");
  return info;
}

// The architecture keys that must match for parameters to load.
std::string ArchitectureOf(const nn::ModelConfig& m, bool centralized) {
  const auto& e = m.embedding;
  // The critic's effective kind, named only when it differs from the actor's ("same" and
  // the actor's own kind build the same network).
  const std::string critic = m.critic_embedding == "same" ? e.kind : m.critic_embedding;
  return fmt::format("hidden={} hidden_layers={} set_dim={} phi_layers={} activation={} "
                     "share_embedding={} centralized_critic={}{}{}",
                     e.hidden, e.hidden_layers, e.set_dim, e.phi_layers, e.activation,
                     m.share_embedding, centralized, m.bound_mean ? " bound_mean" : "",
                     critic == e.kind ? "" : " critic_embedding=" + critic);
}

}  // namespace

std::string PerimeterPpo::CheckpointBytes() const {
  torch::serialize::OutputArchive ar;
  WriteInt(ar, "format_version", kCheckpointFormat);
  ar.write("embedding", c10::IValue(model_->embedding_kind()));
  ar.write("config_toml", c10::IValue(config::ToTomlString(config_)));
  ar.write("architecture",
           c10::IValue(ArchitectureOf(config_.model, config_.ppo.centralized_critic)));
  WriteInt(ar, "env_steps", env_steps_);
  WriteInt(ar, "agent_steps", agent_steps_);
  WriteInt(ar, "iteration", iteration_);
  WriteInt(ar, "episodes", episodes_);
  ar.write("wall_seconds", c10::IValue(wall_seconds_));
  WriteInt(ar, "max_mates", spec_.max_mates);
  WriteInt(ar, "max_foes", spec_.max_foes);
  torch::serialize::OutputArchive model_ar, opt_ar;
  model_->save(model_ar);
  optimizer_->save(opt_ar);
  ar.write("model", model_ar);
  ar.write("optimizer", opt_ar);
  std::ostringstream os;
  ar.save_to(os);
  return os.str();
}

void PerimeterPpo::LoadCheckpointBytes(const std::string& bytes) {
  torch::serialize::InputArchive ar;
  LoadArchive(&ar, bytes, "checkpoint");
  const CheckpointInfo info = ReadInfo(ar, "checkpoint");
  ThrowUnless(info.embedding == model_->embedding_kind(),
              "the checkpoint holds a '{}' embedding but '{}' was requested; resume with "
              "--embedding {} or start a new run directory",
              info.embedding, model_->embedding_kind(), info.embedding);
  const std::string arch = ReadString(ar, "architecture");
  const std::string want = ArchitectureOf(config_.model, config_.ppo.centralized_critic);
  ThrowUnless(arch == want, "the checkpoint's network ({}) differs from the requested one ({})",
              arch, want);
  if (info.embedding == "concat") {
    const int64_t mates = ReadInt(ar, "max_mates"), foes = ReadInt(ar, "max_foes");
    ThrowUnless(mates == spec_.max_mates && foes == spec_.max_foes,
                "the checkpoint's concat policy was trained with {} teammate and {} attacker "
                "slots; this arena has {} and {} (concatenation cannot change swarm size)",
                mates, foes, spec_.max_mates, spec_.max_foes);
  }
  torch::serialize::InputArchive model_ar, opt_ar;
  ar.read("model", model_ar);
  ar.read("optimizer", opt_ar);
  model_->load(model_ar);
  optimizer_->load(opt_ar);
  env_steps_ = info.env_steps;
  agent_steps_ = info.agent_steps;
  iteration_ = info.iteration;
  episodes_ = info.episodes;
  wall_seconds_ = info.wall_seconds;
  // Continue with fresh, iteration-dependent streams (the arenas restart their episodes):
  // a resumed run is a faithful continuation, not a bit-identical replay.
  rng_.Seed(config_.run.seed, 0x5050'0000ull + static_cast<uint64_t>(iteration_));
  batch_ = std::make_unique<ep::PerimeterBatch>(
      config_.env, static_cast<int>(num_envs_),
      HashCombine(config_.run.seed, static_cast<uint64_t>(iteration_)), pool_.get());
  batch_->Reset(Buffers());
}

CheckpointInfo ReadCheckpointInfo(const std::filesystem::path& path) {
  const std::string bytes = io::ReadFile(path);
  torch::serialize::InputArchive ar;
  LoadArchive(&ar, bytes, path.string());
  return ReadInfo(ar, path.string());
}

std::pair<nn::ActorCritic, TrainConfig> LoadPolicyCheckpoint(const std::filesystem::path& path) {
  const std::string bytes = io::ReadFile(path);
  torch::serialize::InputArchive ar;
  LoadArchive(&ar, bytes, path.string());
  const CheckpointInfo info = ReadInfo(ar, path.string());
  TrainConfig config = config::FromString<TrainConfig>(info.config_toml, path.string());
  // Checkpoints written before model.critic_embedding existed had a critic of the actor's
  // kind; their stored config lacks the key, whose default is now "mean".
  if (info.config_toml.find("critic_embedding") == std::string::npos) {
    config.model.critic_embedding = "same";
  }
  const auto spec = ep::MakeSpec(config.env);
  const int extra = config.ppo.centralized_critic ? CentralizedDim(spec) : 0;
  nn::ActorCritic model(config.model, DimsOf(spec), spec.action_dim, extra);
  model->set_relative_obs(!config.env.observation.absolute);
  try {
    torch::serialize::InputArchive model_ar;
    ar.read("model", model_ar);
    model->load(model_ar);
  } catch (const c10::Error& e) {
    throw Error(fmt::format("{}: the stored parameters do not match the network its config "
                            "describes (torch: {})",
                            path.string(), e.what_without_backtrace()));
  }
  model->eval();
  return {model, config};
}

// ------------------------------------------------------------------ execution

torch::Tensor LearnedPolicy::ActBatch(const nn::SetBatch& obs) {
  torch::NoGradGuard no_grad;
  return model_->Mean(obs);
}

void LearnedPolicy::Act(const ep::PerimeterArena& arena, float* actions) {
  const auto& s = arena.spec();
  if (rows_ != s.num_defenders || mates_ != s.max_mates || foes_ != s.max_foes) {
    obs_ = ObsTensors::Zeros(s.num_defenders, s);
    rows_ = s.num_defenders;
    mates_ = s.max_mates;
    foes_ = s.max_foes;
  }
  ep::PerimeterObsView view{obs_.self.data_ptr<float>(), obs_.mates.data_ptr<float>(),
                            obs_.mate_mask.data_ptr<float>(), obs_.foes.data_ptr<float>(),
                            obs_.foe_mask.data_ptr<float>()};
  // Adapter: PerimeterArena::WriteObservation is non-const (it uses scratch buffers) while
  // policies receive a const arena. The arenas handed to policies are non-const objects
  // (EvaluatePolicy / RecordPerimeterReplay own them), and writing the observation does not
  // change the simulated state, so the cast is well defined.
  const_cast<ep::PerimeterArena&>(arena).WriteObservation(view);
  const auto a = ActBatch(obs_.Batch()).contiguous();
  std::memcpy(actions, a.data_ptr<float>(), sizeof(float) * a.numel());
  if (stochastic_) {
    const auto sigma = model_->log_std().exp().contiguous();
    const float* sp = sigma.data_ptr<float>();
    const int64_t adim = sigma.numel();
    for (int64_t i = 0; i < a.numel(); ++i) {
      actions[i] += sp[i % adim] * static_cast<float>(rng_.Normal());
    }
  }
}

ep::PerimeterPolicy LearnedPolicy::AsPolicy() {
  return [this](const ep::PerimeterArena& arena, float* actions) { Act(arena, actions); };
}

// ------------------------------------------------------------------ training loop

const std::vector<std::string>& MetricColumns() {
  static const std::vector<std::string> cols = {
      "env_steps",      "agent_steps",   "iteration",     "episodes",
      "team_reward",    "win_rate",      "loss_rate",     "interdictions",
      "episode_length", "window_episodes", "policy_loss", "value_loss",
      "entropy",        "approx_kl",     "clip_fraction", "explained_variance",
      "learning_rate",  "env_steps_per_s", "agent_steps_per_s", "rollout_s",
      "update_s",       "wall_s"};
  return cols;
}

TrainSummary Train(const TrainConfig& config, const std::filesystem::path& out, bool resume,
                   const std::string& command_line, bool show_progress) {
  config.Validate();
  const auto latest = out / "checkpoints" / "latest.pt";
  if (resume) {
    ThrowUnless(std::filesystem::exists(latest),
                "--resume: no checkpoint at {} (nothing to resume)", latest.string());
  } else {
    ThrowUnless(!std::filesystem::exists(latest),
                "{} already holds a run (checkpoints/latest.pt); pass --resume to continue it "
                "or choose another --out",
                out.string());
  }
  PerimeterPpo ppo(config);
  if (resume) ppo.LoadCheckpointBytes(io::ReadFile(latest));
  io::RunDir dir(out, config::ToTomlString(config), command_line);
  dir.UpdateMeta({{"embedding", config.model.embedding.kind},
                  {"seed", config.run.seed},
                  {"torch_threads", config.run.torch_threads},
                  {"resumed_from_env_steps", ppo.env_steps()}});
  io::MetricsCsv csv(dir.metrics_csv(), MetricColumns(), resume);

  std::deque<std::pair<int64_t, ep::EpisodeStats>> window;
  const int64_t total = config.run.total_env_steps;
  Progress progress(fmt::format("perimeter train {}", config.model.embedding.kind), total,
                    "env steps");
  const auto start = std::chrono::steady_clock::now();
  const double wall0 = ppo.wall_seconds();
  int64_t next_log = ppo.env_steps() + config.run.log_interval_env_steps;
  int64_t next_ckpt = (ppo.env_steps() / config.run.checkpoint_interval_env_steps + 1) *
                      config.run.checkpoint_interval_env_steps;
  double since_log_seconds = 0;
  int64_t since_log_env = 0, since_log_agent = 0;
  double rollout_s = 0, update_s = 0;
  TrainSummary summary;
  std::vector<double> row(MetricColumns().size());
  if (show_progress) progress.Update(ppo.env_steps());

  while (ppo.env_steps() < total) {
    const auto it0 = std::chrono::steady_clock::now();
    const IterationStats st = ppo.Iterate();
    since_log_seconds += Seconds(it0);
    since_log_env += st.env_steps;
    since_log_agent += st.agent_steps;
    rollout_s += st.rollout_seconds;
    update_s += st.update_seconds;
    for (auto& e : ppo.TakeFinishedEpisodes()) window.push_back(e);
    while (!window.empty() && window.front().first <= ppo.env_steps() -
                                                          config.run.metrics_window_env_steps) {
      window.pop_front();
    }
    double reward = NAN, win = NAN, loss = NAN, inter = NAN, len = NAN;
    if (!window.empty()) {
      reward = win = loss = inter = len = 0;
      for (const auto& [t, e] : window) {
        reward += e.team_reward;
        win += e.win;
        loss += e.loss;
        inter += e.interdictions;
        len += e.length;
      }
      const double n = static_cast<double>(window.size());
      reward /= n;
      win /= n;
      loss /= n;
      inter /= n;
      len /= n;
    }
    const double wall = wall0 + Seconds(start);
    ppo.set_wall_seconds(wall);
    const bool last = ppo.env_steps() >= total;
    if (ppo.env_steps() >= next_log || last) {
      row = {double(ppo.env_steps()), double(ppo.agent_steps()), double(ppo.iteration()),
             double(ppo.episodes()), reward, win, loss, inter, len, double(window.size()),
             st.policy_loss, st.value_loss, st.entropy, st.approx_kl, st.clip_fraction,
             st.explained_variance, st.learning_rate, since_log_env / since_log_seconds,
             since_log_agent / since_log_seconds, rollout_s, update_s, wall};
      csv.Write(row);
      since_log_seconds = 0;
      since_log_env = since_log_agent = 0;
      rollout_s = update_s = 0;
      while (next_log <= ppo.env_steps()) next_log += config.run.log_interval_env_steps;
      const std::string bytes = ppo.CheckpointBytes();
      io::AtomicWriteFile(latest, bytes);
      if (ppo.env_steps() >= next_ckpt || last) {
        io::AtomicWriteFile(out / "checkpoints" /
                                fmt::format("step_{:09d}.pt", ppo.env_steps()),
                            bytes);
        while (next_ckpt <= ppo.env_steps()) next_ckpt += config.run.checkpoint_interval_env_steps;
      }
    }
    summary.final_team_reward = reward;
    summary.final_win_rate = win;
    if (show_progress) {
      progress.Update(ppo.env_steps(),
                      fmt::format("team reward {:.0f}  win {:.2f}", reward, win));
    }
  }
  summary.env_steps = ppo.env_steps();
  summary.wall_seconds = wall0 + Seconds(start);
  if (show_progress) {
    progress.Finish(fmt::format("team reward {:.0f}  win {:.2f}", summary.final_team_reward,
                                summary.final_win_rate));
  }
  dir.Finish({{"env_steps", summary.env_steps},
              {"wall_seconds", summary.wall_seconds},
              {"final_team_reward", summary.final_team_reward},
              {"final_win_rate", summary.final_win_rate}});
  return summary;
}

}  // namespace counterswarm::rl::ppo
