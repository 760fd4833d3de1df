#include "counterswarm/rl/sac/sac.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/thread_pool.h"

namespace counterswarm::rl::sac {

void SacConfig::Validate() const {
  ThrowUnless(num_envs >= 1 && num_envs <= 65536, "sac.num_envs must be in [1, 65536], got {}",
              num_envs);
  ThrowUnless(ticks_per_iteration >= 1 && ticks_per_iteration <= 1'000'000,
              "sac.ticks_per_iteration must be in [1, 1000000], got {}", ticks_per_iteration);
  ThrowUnless(buffer_size >= 1 && buffer_size <= 100'000'000,
              "sac.buffer_size must be in [1, 100000000], got {}", buffer_size);
  ThrowUnless(batch_size >= 1 && batch_size <= 65536, "sac.batch_size must be in [1, 65536], got {}",
              batch_size);
  ThrowUnless(learning_starts >= 0, "sac.learning_starts must be >= 0, got {}", learning_starts);
  ThrowUnless(gradient_steps_per_sample >= 0 && gradient_steps_per_sample <= 64,
              "sac.gradient_steps_per_sample must be in [0, 64], got {}",
              gradient_steps_per_sample);
  ThrowUnless(hidden >= 1 && hidden <= 4096, "sac.hidden must be in [1, 4096], got {}", hidden);
  ThrowUnless(hidden_layers >= 1 && hidden_layers <= 8, "sac.hidden_layers must be in [1, 8], got {}",
              hidden_layers);
  ThrowUnless(gamma >= 0 && gamma <= 1, "sac.gamma must be in [0, 1], got {}", gamma);
  ThrowUnless(tau > 0 && tau <= 1, "sac.tau must be in (0, 1], got {}", tau);
  for (const auto& [key, lr] : {std::pair{"actor_lr", actor_lr}, std::pair{"critic_lr", critic_lr},
                                std::pair{"alpha_lr", alpha_lr}}) {
    ThrowUnless(lr > 0 && lr <= 1, "sac.{} must be in (0, 1], got {}", key, lr);
  }
  ThrowUnless(initial_alpha > 0 && std::isfinite(initial_alpha),
              "sac.initial_alpha must be > 0, got {}", initial_alpha);
  ThrowUnless(std::isfinite(target_entropy_per_dim) && std::abs(target_entropy_per_dim) <= 100,
              "sac.target_entropy_per_dim must be in [-100, 100], got {}", target_entropy_per_dim);
  ThrowUnless(learner_threads >= 0 && learner_threads <= 256,
              "sac.learner_threads must be in [0, 256] (0 = all cores), got {}", learner_threads);
}

fused::SacConfig LearnerConfig(const SacConfig& c, int obs_dim, int act_dim) {
  fused::SacConfig f;
  f.obs_dim = obs_dim;
  f.act_dim = act_dim;
  f.hidden = c.hidden;
  f.hidden_layers = c.hidden_layers;
  f.gamma = c.gamma;
  f.tau = c.tau;
  f.actor_lr = c.actor_lr;
  f.critic_lr = c.critic_lr;
  f.alpha_lr = c.alpha_lr;
  f.initial_log_alpha = std::log(c.initial_alpha);
  f.autotune = c.autotune;
  f.target_entropy = c.target_entropy_per_dim * act_dim;
  f.threads = c.learner_threads > 0 ? c.learner_threads : ThreadPool::DefaultThreads();
  return f;
}

namespace {

int ObsDim(const env::EnvSpec& spec) {
  int64_t d = 0;
  for (const auto& f : spec.obs) d += f.size();
  ThrowUnless(d >= 1 && d <= 1'000'000, "env '{}': observation of {} numbers per agent", spec.name,
              d);
  return static_cast<int>(d);
}

const env::EnvSpec& CheckedSpec(const env::BatchedEnv* batch) {
  ThrowUnless(batch != nullptr, "SAC needs a batch of envs");
  return batch->spec();
}

}  // namespace

Sac::Sac(std::unique_ptr<env::BatchedEnv> batch, const SacConfig& config, uint64_t seed)
    : batch_(std::move(batch)),
      config_((config.Validate(), config)),
      seed_(seed),
      agents_(CheckedSpec(batch_.get()).agents_per_env),
      obs_dim_(ObsDim(batch_->spec())),
      act_dim_(batch_->spec().action.dim),
      learner_(LearnerConfig(config, obs_dim_, act_dim_)),
      replay_(config.buffer_size, obs_dim_, act_dim_),
      rng_(seed, 0x5AC0'0000ull),
      storage_(batch_->spec(), batch_->num_envs(), /*with_final_obs=*/true) {
  const env::EnvSpec& spec = batch_->spec();
  for (int a = 0; a < agents_; ++a) {
    const int team = spec.team_of.empty() ? 0 : spec.team_of[a];
    (team == 0 ? learner_agents_ : opponent_agents_).push_back(a);
  }
  ThrowUnless(!learner_agents_.empty(), "env '{}' has no agent of team 0 to learn", spec.name);
  if (!spec.action.low.empty()) {
    ThrowUnless(spec.action.low.size() == static_cast<size_t>(act_dim_) &&
                    spec.action.high.size() == static_cast<size_t>(act_dim_),
                "env '{}': action range of {} / {} components for a {}-dim action", spec.name,
                spec.action.low.size(), spec.action.high.size(), act_dim_);
    for (int k = 0; k < act_dim_; ++k) {
      ThrowUnless(std::isfinite(spec.action.low[k]) && std::isfinite(spec.action.high[k]) &&
                      spec.action.low[k] < spec.action.high[k],
                  "env '{}': SAC needs a bounded action range, component {} is [{}, {}]",
                  spec.name, k, spec.action.low[k], spec.action.high[k]);
    }
    act_low_ = spec.action.low;
    act_high_ = spec.action.high;
  }
  learner_.InitParams(seed);
  const int64_t e = batch_->num_envs();
  const int64_t learners = e * static_cast<int64_t>(learner_agents_.size());
  const int64_t opponents = e * static_cast<int64_t>(opponent_agents_.size());
  l_obs_.resize(learners * obs_dim_);
  l_act_.resize(learners * act_dim_);
  eps_.resize(learners * act_dim_);
  o_obs_.resize(opponents * obs_dim_);
  o_act_.resize(opponents * act_dim_);
  o_env_.resize(opponents);
  env_actions_.resize(e * agents_ * act_dim_);
  batch_->Reset(storage_.buffers());
  Flatten(storage_.buffers().obs, &flat_obs_);
}

std::vector<std::string> Sac::MetricColumns() const {
  return {"critic_loss", "actor_loss", "alpha", "alpha_loss", "log_pi", "q_mean",
          "updates",     "buffer_size"};
}

void Sac::Flatten(const std::vector<std::span<float>>& fields, std::vector<float>* out) const {
  const env::EnvSpec& spec = batch_->spec();
  const int64_t rows = batch_->num_rows();
  out->resize(rows * obs_dim_);
  int64_t off = 0;
  for (size_t f = 0; f < spec.obs.size(); ++f) {
    const int64_t s = spec.obs[f].size();
    const float* src = fields[f].data();
    for (int64_t r = 0; r < rows; ++r) {
      std::memcpy(out->data() + r * obs_dim_ + off, src + r * s, sizeof(float) * s);
    }
    off += s;
  }
}

void Sac::Act(std::span<const float> obs, int64_t n, bool deterministic, std::span<float> actions) {
  ThrowUnless(obs.size() == static_cast<size_t>(n * obs_dim_) &&
                  actions.size() == static_cast<size_t>(n * act_dim_),
              "Sac::Act: {} observations need {} and {} numbers, got {} and {}", n, n * obs_dim_,
              n * act_dim_, obs.size(), actions.size());
  if (deterministic) {
    learner_.Act(obs.data(), n, nullptr, actions.data());
    return;
  }
  eps_.resize(std::max(eps_.size(), static_cast<size_t>(n * act_dim_)));
  for (int64_t i = 0; i < n * act_dim_; ++i) eps_[i] = static_cast<float>(rng_.Normal());
  learner_.Act(obs.data(), n, eps_.data(), actions.data());
}

void Sac::Tick() {
  const int e_count = batch_->num_envs();
  const int64_t nl = static_cast<int64_t>(learner_agents_.size());
  // 1. Learner actions (random warm-up, then the actor).
  for (int e = 0; e < e_count; ++e) {
    for (int64_t k = 0; k < nl; ++k) {
      const int64_t row = int64_t{e} * agents_ + learner_agents_[k];
      std::memcpy(&l_obs_[(e * nl + k) * obs_dim_], &flat_obs_[row * obs_dim_],
                  sizeof(float) * obs_dim_);
    }
  }
  const int64_t n = e_count * nl;
  if (replay_.added() < config_.learning_starts) {
    for (auto& a : l_act_) a = static_cast<float>(rng_.Uniform(-1.0, 1.0));
  } else {
    Act(l_obs_, n, /*deterministic=*/false, l_act_);
  }
  // 2. Opponent actions, in one call over all envs.
  const int64_t no = static_cast<int64_t>(opponent_agents_.size());
  if (no > 0) {
    for (int e = 0; e < e_count; ++e) {
      for (int64_t k = 0; k < no; ++k) {
        const int64_t row = int64_t{e} * agents_ + opponent_agents_[k];
        std::memcpy(&o_obs_[(e * no + k) * obs_dim_], &flat_obs_[row * obs_dim_],
                    sizeof(float) * obs_dim_);
        o_env_[e * no + k] = e;
      }
    }
    if (opponent_) {
      opponent_(o_obs_, o_env_, o_act_);
    } else {
      std::fill(o_act_.begin(), o_act_.end(), 0.f);
    }
  }
  // Scatter into the env's layout, mapped to its action range.
  auto put = [&](int e, int agent, const float* a) {
    float* dst = &env_actions_[(int64_t{e} * agents_ + agent) * act_dim_];
    for (int c = 0; c < act_dim_; ++c) {
      const float x = std::clamp(a[c], -1.f, 1.f);
      dst[c] = act_low_.empty() ? x : act_low_[c] + 0.5f * (x + 1.f) * (act_high_[c] - act_low_[c]);
    }
  };
  for (int e = 0; e < e_count; ++e) {
    for (int64_t k = 0; k < nl; ++k) put(e, learner_agents_[k], &l_act_[(e * nl + k) * act_dim_]);
    for (int64_t k = 0; k < no; ++k) put(e, opponent_agents_[k], &o_act_[(e * no + k) * act_dim_]);
  }
  // 3. Step, store the learners' transitions.
  const env::BatchBuffers& buf = storage_.buffers();
  batch_->Step(env_actions_, buf);
  Flatten(buf.obs, &flat_obs_);
  bool any_done = false;
  for (int e = 0; e < e_count; ++e) any_done = any_done || buf.terminated[e] || buf.truncated[e];
  if (any_done) Flatten(buf.final_obs, &flat_final_);
  for (int e = 0; e < e_count; ++e) {
    const bool ended = buf.terminated[e] || buf.truncated[e];
    for (int64_t k = 0; k < nl; ++k) {
      const int64_t row = int64_t{e} * agents_ + learner_agents_[k];
      const float* next = ended ? &flat_final_[row * obs_dim_] : &flat_obs_[row * obs_dim_];
      replay_.Add({&l_obs_[(e * nl + k) * obs_dim_], static_cast<size_t>(obs_dim_)},
                  {&l_act_[(e * nl + k) * act_dim_], static_cast<size_t>(act_dim_)},
                  buf.reward[row], {next, static_cast<size_t>(obs_dim_)}, buf.terminated[e] != 0);
    }
  }
  env_steps_ += e_count;
  agent_steps_ += n;
  for (auto& ep : batch_->TakeFinishedEpisodes()) {
    finished_.emplace_back(env_steps_, ep);
    ++episodes_;
  }
  if (any_done && on_episode_end_) {
    for (int e = 0; e < e_count; ++e) {
      if (buf.terminated[e] || buf.truncated[e]) on_episode_end_(e);
    }
  }
  // 4. Updates.
  if (replay_.added() < config_.learning_starts) return;
  update_credit_ += config_.gradient_steps_per_sample * static_cast<double>(n);
  const int64_t bs = config_.batch_size;
  eps_next_.resize(bs * act_dim_);
  eps_cur_.resize(bs * act_dim_);
  while (update_credit_ >= 1.0) {
    update_credit_ -= 1.0;
    const fused::SacBatch b = replay_.Sample(bs, rng_);
    for (auto& x : eps_next_) x = static_cast<float>(rng_.Normal());
    for (auto& x : eps_cur_) x = static_cast<float>(rng_.Normal());
    const fused::SacStats st = learner_.Update(b, eps_next_.data(), eps_cur_.data());
    ++updates_;
    s_critic_ += st.critic_loss;
    s_actor_ += st.actor_loss;
    s_alpha_ += st.alpha;
    s_alpha_loss_ += st.alpha_loss;
    s_logp_ += st.log_pi;
    s_q_ += st.qf1_mean;
    ++s_n_;
  }
}

void Sac::RunTicks(int ticks) {
  for (int t = 0; t < ticks; ++t) Tick();
}

void Sac::WriteMetrics(io::MetricsRow* row) {
  const double k = s_n_ > 0 ? 1.0 / static_cast<double>(s_n_) : 0.0;
  row->Set("critic_loss", s_critic_ * k);
  row->Set("actor_loss", s_actor_ * k);
  row->Set("alpha", s_n_ > 0 ? s_alpha_ * k : std::exp(learner_.log_alpha()));
  row->Set("alpha_loss", s_alpha_loss_ * k);
  row->Set("log_pi", s_logp_ * k);
  row->Set("q_mean", s_q_ * k);
  row->Set("updates", static_cast<double>(updates_));
  row->Set("buffer_size", static_cast<double>(replay_.size()));
  s_critic_ = s_actor_ = s_alpha_ = s_alpha_loss_ = s_logp_ = s_q_ = 0;
  s_n_ = 0;
}

IterationInfo Sac::Iterate(io::MetricsRow* row) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const int64_t env0 = env_steps_, agent0 = agent_steps_;
  RunTicks(config_.ticks_per_iteration);
  ++iteration_;
  WriteMetrics(row);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  // Acting, stepping and updating interleave tick by tick; the split is not timed.
  return {env_steps_ - env0, agent_steps_ - agent0, seconds, 0.0};
}

void Sac::LoadNetworks(const fused::SacLearner& from) {
  const fused::SacConfig& a = from.config();
  const fused::SacConfig& b = learner_.config();
  ThrowUnless(a.obs_dim == b.obs_dim && a.act_dim == b.act_dim && a.hidden == b.hidden &&
                  a.hidden_layers == b.hidden_layers,
              "cannot start from networks of obs {} / action {} / {}×{} hidden: this learner's "
              "are {} / {} / {}×{}",
              a.obs_dim, a.act_dim, a.hidden_layers, a.hidden, b.obs_dim, b.act_dim,
              b.hidden_layers, b.hidden);
  std::memcpy(learner_.actor_params(), from.actor_params(),
              from.actor_table().size() * sizeof(float));
  std::memcpy(learner_.critic_params(), from.critic_params(),
              from.critic_table().size() * sizeof(float));
  std::memcpy(learner_.target_params(), from.target_params(),
              from.critic_table().size() * sizeof(float));
  learner_.set_log_alpha(from.log_alpha());
  learner_.RefreshCopies();
}

void Sac::ResetAlpha() { learner_.set_log_alpha(static_cast<float>(std::log(config_.initial_alpha))); }

std::vector<std::pair<int64_t, env::EpisodeStats>> Sac::TakeFinishedEpisodes() {
  auto out = std::move(finished_);
  finished_.clear();
  return out;
}

// ------------------------------------------------------------------ checkpoints

namespace {

constexpr int64_t kSacMagic = 0x53414331;  // "SAC1"

struct Writer {
  std::string s;
  void I64(int64_t v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void F64(double v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void Floats(const float* p, size_t n) {
    I64(static_cast<int64_t>(n));
    s.append(reinterpret_cast<const char*>(p), n * sizeof(float));
  }
};

struct Reader {
  const std::string& s;
  size_t pos = 0;
  void Need(size_t n) const {
    ThrowUnless(pos + n <= s.size(), "sac section truncated at byte {} of {}", pos, s.size());
  }
  int64_t I64() {
    Need(8);
    int64_t v;
    std::memcpy(&v, s.data() + pos, 8);
    pos += 8;
    return v;
  }
  double F64() {
    Need(8);
    double v;
    std::memcpy(&v, s.data() + pos, 8);
    pos += 8;
    return v;
  }
  void Floats(float* p, size_t n, const char* what) {
    const int64_t m = I64();
    ThrowUnless(m == static_cast<int64_t>(n), "sac section: {} holds {} numbers, this run needs {}",
                what, m, n);
    Need(n * sizeof(float));
    std::memcpy(p, s.data() + pos, n * sizeof(float));
    pos += n * sizeof(float);
  }
};

void PutAdam(Writer* w, const fused::Adam& a) {
  w->I64(a.step());
  w->Floats(a.exp_avg().data(), a.exp_avg().size());
  w->Floats(a.exp_avg_sq().data(), a.exp_avg_sq().size());
}
void GetAdam(Reader* r, fused::Adam* a, const char* what) {
  a->set_step(r->I64());
  r->Floats(a->exp_avg().data(), a->exp_avg().size(), what);
  r->Floats(a->exp_avg_sq().data(), a->exp_avg_sq().size(), what);
}

}  // namespace

void Sac::SaveTo(io::Checkpoint* checkpoint) const {
  Writer w;
  w.I64(kSacMagic);
  for (int64_t v : {int64_t{obs_dim_}, int64_t{act_dim_}, int64_t{config_.hidden},
                    int64_t{config_.hidden_layers}}) {
    w.I64(v);
  }
  for (int64_t v : {env_steps_, agent_steps_, iteration_, episodes_, updates_}) w.I64(v);
  w.F64(update_credit_);
  auto& l = const_cast<fused::SacLearner&>(learner_);
  w.Floats(l.actor_params(), l.actor_table().size());
  w.Floats(l.critic_params(), l.critic_table().size());
  w.Floats(l.target_params(), l.critic_table().size());
  w.F64(learner_.log_alpha());
  PutAdam(&w, l.actor_adam());
  PutAdam(&w, l.critic_adam());
  PutAdam(&w, l.alpha_adam());
  checkpoint->Set("sac", std::move(w.s));
  if (config_.checkpoint_replay_buffer) checkpoint->Set("sac.replay", replay_.Serialize());
}

void Sac::LoadFrom(const io::Checkpoint& checkpoint, const std::string& what) {
  try {
    Reader r{checkpoint.Get("sac", what)};
    ThrowUnless(r.I64() == kSacMagic, "not a SAC section (wrong magic)");
    const int64_t od = r.I64(), ad = r.I64(), hidden = r.I64(), layers = r.I64();
    ThrowUnless(od == obs_dim_ && ad == act_dim_ && hidden == config_.hidden &&
                    layers == config_.hidden_layers,
                "the checkpoint's networks are obs {} / action {} / {}×{} hidden; this run's are "
                "{} / {} / {}×{} (another env or [sac] hidden sizes?)",
                od, ad, layers, hidden, obs_dim_, act_dim_, config_.hidden_layers, config_.hidden);
    env_steps_ = r.I64();
    agent_steps_ = r.I64();
    iteration_ = r.I64();
    episodes_ = r.I64();
    updates_ = r.I64();
    update_credit_ = r.F64();
    r.Floats(learner_.actor_params(), learner_.actor_table().size(), "actor");
    r.Floats(learner_.critic_params(), learner_.critic_table().size(), "critics");
    r.Floats(learner_.target_params(), learner_.critic_table().size(), "target critics");
    learner_.set_log_alpha(static_cast<float>(r.F64()));
    GetAdam(&r, &learner_.actor_adam(), "actor Adam");
    GetAdam(&r, &learner_.critic_adam(), "critic Adam");
    GetAdam(&r, &learner_.alpha_adam(), "alpha Adam");
    ThrowUnless(r.pos == r.s.size(), "sac section has {} trailing bytes", r.s.size() - r.pos);
    learner_.RefreshCopies();
    if (const std::string* rb = checkpoint.Find("sac.replay")) replay_.Deserialize(*rb);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", what, e.what()));
  }
  // Episodes in flight are not in the checkpoint: restart every env from streams of the
  // resumed step count (as PPO does), so the resumed run is deterministic too.
  rng_.Seed(seed_, 0x5AC0'0000ull + static_cast<uint64_t>(env_steps_));
  batch_->Reset(storage_.buffers());
  Flatten(storage_.buffers().obs, &flat_obs_);
}

std::unique_ptr<fused::SacLearner> LearnerFromCheckpoint(const io::Checkpoint& checkpoint,
                                                         const std::string& what) {
  try {
    Reader r{checkpoint.Get("sac", what)};
    ThrowUnless(r.I64() == kSacMagic, "not a SAC section (wrong magic)");
    const int64_t od = r.I64(), ad = r.I64(), hidden = r.I64(), layers = r.I64();
    ThrowUnless(od >= 1 && od <= 1'000'000 && ad >= 1 && ad <= 1000 && hidden >= 1 &&
                    hidden <= 4096 && layers >= 1 && layers <= 8,
                "network sizes out of range (obs {}, action {}, {}×{} hidden)", od, ad, layers,
                hidden);
    for (int k = 0; k < 5; ++k) r.I64();  // counters
    r.F64();
    fused::SacConfig c;
    c.obs_dim = static_cast<int>(od);
    c.act_dim = static_cast<int>(ad);
    c.hidden = static_cast<int>(hidden);
    c.hidden_layers = static_cast<int>(layers);
    auto learner = std::make_unique<fused::SacLearner>(c);
    r.Floats(learner->actor_params(), learner->actor_table().size(), "actor");
    r.Floats(learner->critic_params(), learner->critic_table().size(), "critics");
    r.Floats(learner->target_params(), learner->critic_table().size(), "target critics");
    learner->set_log_alpha(static_cast<float>(r.F64()));
    learner->RefreshCopies();
    return learner;
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", what, e.what()));
  }
}

}  // namespace counterswarm::rl::sac
