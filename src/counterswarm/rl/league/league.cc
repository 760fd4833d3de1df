#include "counterswarm/rl/league/league.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/common/rng.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/dogfight/dogfight_env.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/io/checkpoint.h"
#include "counterswarm/io/run_dir.h"
#include "counterswarm/rl/core/trainer.h"
#include "counterswarm/rl/league/match_replay.h"
#include "counterswarm/rl/league/opponent_sampler.h"
#include "counterswarm/rl/league/player.h"

namespace counterswarm::rl::league {

namespace fs = std::filesystem;
using env::dogfight::DogfightEnv;
using env::dogfight::Termination;

void LeagueOptions::Validate() const {
  ThrowUnless(generations >= 1 && generations <= 1000,
              "league.generations must be in [1, 1000], got {}", generations);
  ThrowUnless(steps_per_generation >= 1, "league.steps_per_generation must be >= 1, got {}",
              steps_per_generation);
  ThrowUnless(delta >= 0 && delta <= 1, "league.delta must be in [0, 1], got {}", delta);
  ThrowUnless(trainees >= 1 && trainees <= 64, "league.trainees must be in [1, 64], got {}",
              trainees);
  ParseSampling(opponent_sampling);
  ThrowUnless(latest_share >= 0 && latest_share <= 1,
              "league.latest_share must be in [0, 1], got {}", latest_share);
  ThrowUnless(final_lr_fraction >= 0 && final_lr_fraction <= 1,
              "league.final_lr_fraction must be in [0, 1], got {}", final_lr_fraction);
  ThrowUnless(metrics_every_episodes >= 1, "league.metrics_every_episodes must be >= 1, got {}",
              metrics_every_episodes);
  ThrowUnless(checkpoint_interval_env_steps >= 1,
              "league.checkpoint_interval_env_steps must be >= 1, got {}",
              checkpoint_interval_env_steps);
  ThrowUnless(env_threads >= 1 && env_threads <= 256, "league.env_threads must be in [1, 256], got {}",
              env_threads);
}

void LeagueConfig::Validate() const {
  league.Validate();
  sac.Validate();
  env.Validate();
  // Potential-based shaping keeps the optimal policy only under the learner's own discount.
  ThrowUnless(env.aim_shaping.scale == 0.0 || env.aim_shaping.gamma == sac.gamma,
              "env.aim_shaping.gamma ({}) must equal sac.gamma ({}) when env.aim_shaping.scale "
              "> 0: the shaping is potential-based only under the learner's discount",
              env.aim_shaping.gamma, sac.gamma);
}

std::string TraineeName(int generation, int trainee, int trainees) {
  return trainees == 1 ? fmt::format("g{}", generation) : fmt::format("g{}t{}", generation, trainee);
}

namespace {

// Termination cases 1..7 as metric column names.
constexpr const char* kCaseColumns[] = {"n_trainer_crash", "n_trainee_crash",  "n_time_out",
                                        "n_distance",      "n_trainee_interdicts",
                                        "n_trainer_interdicts", "n_both_interdict"};

// One generation's training as an rl::Algorithm: SAC tick by tick, the opponent draw per
// episode, the shaping clock of every arena, and per-row outcome counts.
class GenerationTraining final : public Algorithm {
 public:
  GenerationTraining(sac::Sac* sac, int generation, const LeagueOptions& options,
                     std::vector<std::vector<Player*>> pool, uint64_t seed)
      : sac_(sac),
        generation_(generation),
        options_(options),
        sampler_(generation, options.delta, ParseSampling(options.opponent_sampling),
                 options.latest_share),
        pool_(std::move(pool)),
        seed_(seed),
        rng_(seed, 0x1EA6'0000ull),
        opponent_(sac->batch().num_envs()) {
    for (int e = 0; e < sac_->batch().num_envs(); ++e) Draw(e);
    sac_->set_opponent([this](std::span<const float> obs, std::span<const int> envs,
                              std::span<float> actions) { PlayOpponents(obs, envs, actions); });
  }

  std::vector<std::string> MetricColumns() const override {
    std::vector<std::string> c = sac_->MetricColumns();
    c.insert(c.end(), {"generation", "opponent_generation", "row_episodes", "scripted_episodes",
                       "confrontations", "confrontation_win_rate", "lr_scale"});
    for (const char* k : kCaseColumns) c.push_back(k);
    return c;
  }

  IterationInfo Iterate(io::MetricsRow* row) override {
    const auto t0 = std::chrono::steady_clock::now();
    const int64_t env0 = sac_->env_steps(), agent0 = sac_->agent_steps();
    std::array<int64_t, 7> cases{};
    int64_t episodes = 0, confrontations = 0, confrontation_wins = 0, scripted = 0;
    double opponent_sum = 0;
    const int64_t total = options_.steps_per_generation;
    while (episodes < options_.metrics_every_episodes && sac_->env_steps() < total) {
      for (int e = 0; e < sac_->batch().num_envs(); ++e) {
        static_cast<DogfightEnv&>(sac_->batch().env(e)).set_training_step(sac_->env_steps());
      }
      // A function of the generation's env steps, so --resume continues the same schedule.
      const double progress = static_cast<double>(sac_->env_steps()) / static_cast<double>(total);
      sac_->learner().set_lr_scale(1.0 - (1.0 - options_.final_lr_fraction) * progress);
      sac_->RunTicks(1);
      for (auto& [t, ep] : sac_->TakeFinishedEpisodes()) {
        const int c = static_cast<int>(ep.extra[env::dogfight::kCaseStat]);
        if (c >= 1 && c <= 7) ++cases[c - 1];
        const bool confrontation = ep.extra[env::dogfight::kConfrontationStat] > 0.5;
        confrontations += confrontation;
        confrontation_wins += confrontation && ep.win;
        opponent_sum += opponent_[ep.env].generation;
        scripted += opponent_[ep.env].player->name() == "scripted";
        sampler_.Record(opponent_[ep.env].generation, !ep.win);
        Draw(ep.env);
        ++episodes;
        pending_.push_back(ep);
      }
    }
    ++iteration_;
    // Every episode of this row is stamped with the row's env steps, so the trainer's
    // window (metrics_window_env_steps = 1) holds exactly the row's episodes.
    for (auto& ep : pending_) finished_.emplace_back(sac_->env_steps(), ep);
    pending_.clear();
    sac_->WriteMetrics(row);
    row->Set("generation", generation_);
    row->Set("opponent_generation", episodes > 0 ? opponent_sum / episodes : NAN);
    row->Set("row_episodes", static_cast<double>(episodes));
    row->Set("scripted_episodes", static_cast<double>(scripted));
    row->Set("confrontations", static_cast<double>(confrontations));
    row->Set("confrontation_win_rate",
             confrontations > 0 ? static_cast<double>(confrontation_wins) / confrontations : NAN);
    row->Set("lr_scale", sac_->learner().lr_scale());
    for (int k = 0; k < 7; ++k) row->Set(kCaseColumns[k], static_cast<double>(cases[k]));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return {sac_->env_steps() - env0, sac_->agent_steps() - agent0, s, 0.0};
  }

  int64_t env_steps() const override { return sac_->env_steps(); }
  int64_t agent_steps() const override { return sac_->agent_steps(); }
  int64_t iteration() const override { return iteration_; }
  int64_t episodes() const override { return sac_->episodes(); }
  std::vector<std::pair<int64_t, env::EpisodeStats>> TakeFinishedEpisodes() override {
    auto out = std::move(finished_);
    finished_.clear();
    return out;
  }
  void SaveTo(io::Checkpoint* checkpoint) const override {
    sac_->SaveTo(checkpoint);
    checkpoint->Set("league", fmt::format("{} {}", generation_, iteration_));
  }
  void LoadFrom(const io::Checkpoint& checkpoint, const std::string& what) override {
    sac_->LoadFrom(checkpoint, what);
    int g = 0;
    long long it = 0;
    const std::string& s = checkpoint.Get("league", what);
    ThrowUnless(std::sscanf(s.c_str(), "%d %lld", &g, &it) == 2 && g == generation_,
                "{}: the checkpoint is of generation {}, not {}", what, g, generation_);
    iteration_ = it;
    rng_.Seed(HashCombine(seed_, static_cast<uint64_t>(sac_->env_steps())), 0x1EA6'0000ull);
    for (int e = 0; e < sac_->batch().num_envs(); ++e) Draw(e);
  }

 private:
  struct Opponent {
    int generation = 0;
    Player* player = nullptr;
  };

  void Draw(int e) {
    const int g = sampler_.Draw(rng_);
    const auto& trainees = pool_[g];
    const size_t j = trainees.size() == 1 ? 0 : rng_.UniformInt(trainees.size());
    opponent_[e] = {g, trainees[j]};
  }

  // Each frozen policy in use acts once on all of its rows.
  void PlayOpponents(std::span<const float> obs, std::span<const int> envs,
                     std::span<float> actions) {
    const int od = sac_->obs_dim(), ad = sac_->act_dim();
    players_.clear();
    for (int e : envs) {
      if (std::find(players_.begin(), players_.end(), opponent_[e].player) == players_.end()) {
        players_.push_back(opponent_[e].player);
      }
    }
    for (Player* p : players_) {
      rows_.clear();
      for (size_t r = 0; r < envs.size(); ++r) {
        if (opponent_[envs[r]].player == p) rows_.push_back(r);
      }
      g_obs_.resize(rows_.size() * od);
      g_act_.resize(rows_.size() * ad);
      for (size_t i = 0; i < rows_.size(); ++i) {
        std::memcpy(&g_obs_[i * od], &obs[rows_[i] * od], sizeof(float) * od);
      }
      p->Act(g_obs_, static_cast<int64_t>(rows_.size()), rng_, g_act_);
      for (size_t i = 0; i < rows_.size(); ++i) {
        std::memcpy(&actions[rows_[i] * ad], &g_act_[i * ad], sizeof(float) * ad);
      }
    }
  }

  sac::Sac* sac_;
  int generation_;
  LeagueOptions options_;
  OpponentSampler sampler_;
  std::vector<std::vector<Player*>> pool_;  // [generation] → its trainees
  uint64_t seed_;
  Rng rng_;
  std::vector<Opponent> opponent_;          // per env
  int64_t iteration_ = 0;
  std::vector<env::EpisodeStats> pending_;
  std::vector<std::pair<int64_t, env::EpisodeStats>> finished_;
  std::vector<Player*> players_;
  std::vector<size_t> rows_;
  std::vector<float> g_obs_, g_act_;
};

nlohmann::json PoolJson(const std::vector<PoolEntry>& pool) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : pool) {
    j.push_back({{"name", p.name}, {"generation", p.generation}, {"policy", p.policy.string()}});
  }
  return j;
}

void WritePool(const fs::path& out, const std::vector<PoolEntry>& pool, int generations) {
  const nlohmann::json j = {{"format", "counterswarm-league"},
                            {"version", 1},
                            {"generations", generations},
                            {"pool", PoolJson(pool)}};
  io::AtomicWriteFile(out / "league.json", j.dump(2) + "\n");
}

}  // namespace

std::vector<PoolEntry> ReadPool(const fs::path& run_dir) {
  const fs::path path = run_dir / "league.json";
  ThrowUnless(fs::exists(path), "{}: no league here (league.json missing; was the run started "
              "with counterswarm dogfight train?)", path.string());
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(io::ReadFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not valid JSON ({})", path.string(), e.what()));
  }
  ThrowUnless(j.is_object() && j.value("format", "") == "counterswarm-league" &&
                  j.contains("pool") && j["pool"].is_array(),
              "{}: not a counterswarm league file", path.string());
  std::vector<PoolEntry> pool;
  for (const auto& e : j["pool"]) {
    ThrowUnless(e.is_object() && e.contains("name") && e.contains("generation") &&
                    e.contains("policy"),
                "{}: pool entries need name, generation and policy", path.string());
    PoolEntry p;
    p.name = e["name"].get<std::string>();
    p.generation = e["generation"].get<int>();
    p.policy = e["policy"].get<std::string>();
    pool.push_back(p);
  }
  return pool;
}

LeagueSummary RunLeague(const LeagueConfig& config, const fs::path& out, bool resume,
                        const std::string& command_line, bool progress) {
  config.Validate();
  const LeagueOptions& o = config.league;
  if (resume) {
    ThrowUnless(fs::exists(out / "league.json"),
                "--resume: {} holds no league (league.json); start it without --resume",
                out.string());
  } else {
    ThrowUnless(!fs::exists(out / "league.json"),
                "{} already holds a league; continue it with --resume or replace it with --force",
                out.string());
  }
  // Build one arena before the run directory exists: what only the env checks (an unknown
  // airframe file, say) is then an error that leaves no half-made run behind.
  { const DogfightEnv probe(config.env); }
  io::RunDir run(out, counterswarm::config::ToTomlString(config), command_line);
  const auto start = std::chrono::steady_clock::now();
  std::vector<PoolEntry> pool = resume ? ReadPool(out) : std::vector<PoolEntry>{};
  if (!resume) WritePool(out, pool, o.generations);

  const env::EnvSpec spec = env::dogfight::MakeEnvSpec(config.env);
  int obs_dim = 0;
  for (const auto& f : spec.obs) obs_dim += static_cast<int>(f.size());
  const int act_dim = spec.action.dim;
  // players[g] = the frozen trainees of generation g (0: the random actor).
  std::vector<std::vector<std::unique_ptr<Player>>> players(1);
  players[0].push_back(MakeRandomPlayer("random"));
  for (const auto& p : pool) {
    if (static_cast<int>(players.size()) <= p.generation) players.resize(p.generation + 1);
    players[p.generation].push_back(
        LoadActorPlayer(out / p.policy, obs_dim, act_dim, o.opponent_deterministic, p.name));
  }
  std::unique_ptr<ThreadPool> threads;
  if (o.env_threads > 1) threads = std::make_unique<ThreadPool>(o.env_threads);

  LeagueSummary summary;
  for (int n = 1; n <= o.generations; ++n) {
    if (static_cast<int>(players.size()) <= n) players.resize(n + 1);
    for (int j = 0; j < o.trainees; ++j) {
      const std::string name = TraineeName(n, j, o.trainees);
      const fs::path rel = fs::path("generations") / name;
      const fs::path dir = out / rel;
      const bool done = std::any_of(pool.begin(), pool.end(),
                                    [&](const PoolEntry& p) { return p.name == name; });
      if (done) continue;
      fs::create_directories(dir);
      env::dogfight::DogfightConfig ec = config.env;
      ec.generation = n;
      ec.generation_steps = o.steps_per_generation;
      const uint64_t seed = HashCombine(config.seed, static_cast<uint64_t>(n) * 1000 + j);
      std::vector<std::unique_ptr<env::Env>> envs;
      for (int e = 0; e < config.sac.num_envs; ++e) envs.push_back(std::make_unique<DogfightEnv>(ec));
      auto batch = std::make_unique<env::BatchedEnv>(std::move(envs), seed, threads.get());
      sac::Sac sac(std::move(batch), config.sac, seed);
      if (n > 1) {  // start from the predecessor (trainee j of generation n − 1)
        const std::string prev = TraineeName(n - 1, j, o.trainees);
        const io::Checkpoint ckpt = io::ReadCheckpoint(out / "generations" / prev / "policy.ckpt", "sac");
        sac.LoadNetworks(*sac::LearnerFromCheckpoint(ckpt, prev));
        if (!o.inherit_alpha) sac.ResetAlpha();
      }
      std::vector<std::vector<Player*>> frozen(n);
      for (int g = 0; g < n; ++g) {
        for (auto& p : players[g]) frozen[g].push_back(p.get());
      }
      // Flies in this generation's arena; declared here so that it outlives `algo`.
      const std::unique_ptr<Player> scripted =
          o.scripted_opponent ? MakeScriptedPlayer(ec) : nullptr;
      if (scripted) frozen[0].push_back(scripted.get());
      GenerationTraining algo(&sac, n, o, std::move(frozen), seed);
      TrainerOptions t;
      t.label = fmt::format("dogfight {}", name);
      t.checkpoint_kind = "sac";
      t.total_env_steps = o.steps_per_generation;
      t.log_interval_env_steps = 1;  // a row per iteration = per metrics_every_episodes
      t.checkpoint_interval_env_steps = o.checkpoint_interval_env_steps;
      t.metrics_window_env_steps = 1;  // the row's own episodes (see GenerationTraining)
      t.episode_stats = spec.episode_stats;
      t.show_progress = progress;
      std::unique_ptr<TrainerState> resumed;
      if (resume && fs::exists(LatestCheckpoint(dir))) {
        resumed = std::make_unique<TrainerState>(ResumeTrainer(algo, t, dir));
      }
      const TrainSummary ts = RunTrainer(algo, t, dir, resumed.get());
      // Freeze: the networks without the buffer.
      io::Checkpoint policy;
      policy.kind = "sac";
      sac.SaveTo(&policy);
      policy.sections.erase(std::remove_if(policy.sections.begin(), policy.sections.end(),
                                           [](const auto& s) { return s.first == "sac.replay"; }),
                            policy.sections.end());
      io::WriteCheckpoint(dir / "policy.ckpt", policy);
      players[n].push_back(MakeActorPlayer(sac.learner(), o.opponent_deterministic, name));
      {  // sample episodes of the new trainee for the viewer
        Player& me = *players[n].back();
        auto random = MakeRandomPlayer();
        auto pilot = MakeScriptedPlayer(ec);
        WriteMatchReplay(me, *random, ec, seed, false, dir / "replays" / "vs_random.json");
        WriteMatchReplay(me, *pilot, ec, seed, false, dir / "replays" / "vs_scripted.json");
        if (n > 1) {
          WriteMatchReplay(me, *players[n - 1][0], ec, seed, false,
                           dir / "replays" / fmt::format("vs_{}.json", players[n - 1][0]->name()));
        }
      }
      pool.push_back({name, n, rel / "policy.ckpt"});
      WritePool(out, pool, o.generations);
      summary.final_win_rates.push_back(ts.final_win_rate);
    }
  }
  summary.generations_done = o.generations;
  for (const auto& p : pool) summary.pool.push_back(p.name);
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.Finish({{"generations", summary.generations_done}, {"pool", summary.pool},
              {"wall_seconds", summary.wall_seconds}});
  return summary;
}

}  // namespace counterswarm::rl::league
