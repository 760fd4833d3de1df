#include "counterswarm/rl/league/tournament.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/env/dogfight/dogfight_env.h"
#include "counterswarm/math/rotations.h"
#include "counterswarm/rl/league/arena_observation.h"

namespace counterswarm::rl::league {

using env::dogfight::DogfightEnv;
using env::dogfight::Termination;

namespace {

// Whether `attacker` got `victim` from behind: the victim's heading points away from it.
bool FromBehind(const DogfightEnv& env, int attacker, int victim) {
  const auto& v = env.world().state(victim);
  const auto& a = env.world().state(attacker);
  const double yaw = math::YawOf(v.q_WB);
  const Eigen::Vector2d heading(std::cos(yaw), std::sin(yaw));
  const Eigen::Vector2d to = (a.p_WB - v.p_WB).head<2>();
  return heading.dot(to) < 0;
}

// Own speed away from the opponent above which a drone counts as evading (m/s): hovering
// jitter and slow drift stay below it.
constexpr double kEvadeMps = 1.0;

// Agent `self`'s evasion state against its opponent after a step: whether it is inside the
// opponent's aim (horizontal bearing within the cone's half-angle) and its own velocity
// along the line of sight away from the opponent (m/s, > 0 = moving away).
struct EvasionSample {
  bool aimed_at = false;
  double opening_mps = 0;
  double separation_m = 0;
};
EvasionSample Evasion(const DogfightEnv& env, int self, double half_angle_cos) {
  const auto& s = env.world().state(self);
  const auto& o = env.world().state(1 - self);
  const Eigen::Vector3d d = s.p_WB - o.p_WB;
  EvasionSample e;
  e.separation_m = d.norm();
  if (!(e.separation_m > 1e-9)) return e;
  e.opening_mps = s.v_WB.dot(d) / e.separation_m;
  const double yaw = math::YawOf(o.q_WB);
  const Eigen::Vector2d h(std::cos(yaw), std::sin(yaw));
  const double dh = d.head<2>().norm();
  e.aimed_at = dh > 1e-9 && h.dot(d.head<2>()) >= half_angle_cos * dh;
  return e;
}

}  // namespace

MatchStats PlayMatch(Player& a, Player& b, const env::dogfight::DogfightConfig& config,
                     int episodes, uint64_t seed) {
  ThrowUnless(episodes >= 1, "a match needs at least one episode, got {}", episodes);
  std::vector<std::unique_ptr<DogfightEnv>> envs;
  const env::EnvSpec& spec = [&]() -> const env::EnvSpec& {
    envs.push_back(std::make_unique<DogfightEnv>(config));
    return envs[0]->spec();
  }();
  for (int k = 1; k < episodes; ++k) envs.push_back(std::make_unique<DogfightEnv>(config));
  const int ad = spec.action.dim;
  std::vector<ArenaObservation> obs;
  obs.reserve(episodes);
  for (int k = 0; k < episodes; ++k) {
    Rng rng(seed, static_cast<uint64_t>(k));
    envs[k]->Reset(rng);
    if (k % 2 == 1) envs[k]->Reset(rng);  // the second episode: spawn cubes swapped
    obs.emplace_back(envs[k]->spec());
  }
  const int od = obs[0].dim();
  Rng noise(seed, 0xA7C4'0000ull);
  MatchStats m;
  const env::dogfight::DogfightGeneration& row = config.Row(config.generation);
  const double half_angle_cos = std::cos(std::atan2(row.cone_radius_m, row.cone_length_m));
  // Per episode and seat: whether the drone was evading after the last step (aimed at and
  // moving away faster than kEvadeMps); an onset is a step that starts such a spell.
  auto evading = [&](const EvasionSample& ev) { return ev.aimed_at && ev.opening_mps > kEvadeMps; };
  std::vector<std::array<bool, 2>> was_evading(episodes);
  for (int k = 0; k < episodes; ++k) {
    for (int s = 0; s < 2; ++s) was_evading[k][s] = evading(Evasion(*envs[k], s, half_angle_cos));
  }
  std::vector<int> live;
  std::vector<float> obs_a, obs_b, act_a, act_b, act(2 * ad);
  for (;;) {
    live.clear();
    for (int k = 0; k < episodes; ++k) {
      if (!envs[k]->done()) live.push_back(k);
    }
    if (live.empty()) break;
    const size_t n = live.size();
    obs_a.assign(n * od, 0.f);
    obs_b.assign(n * od, 0.f);
    for (size_t i = 0; i < n; ++i) {
      obs[live[i]].Write(*envs[live[i]], &obs_a[i * od], &obs_b[i * od]);
    }
    act_a.assign(n * ad, 0.f);
    act_b.assign(n * ad, 0.f);
    a.Act(obs_a, static_cast<int64_t>(n), noise, act_a);
    b.Act(obs_b, static_cast<int64_t>(n), noise, act_b);
    for (size_t i = 0; i < n; ++i) {
      DogfightEnv& e = *envs[live[i]];
      std::copy_n(&act_a[i * ad], ad, act.begin());
      std::copy_n(&act_b[i * ad], ad, act.begin() + ad);
      e.Step(act);
      for (int s = 0; s < 2; ++s) {
        const EvasionSample ev = Evasion(e, s, half_angle_cos);
        const bool now = evading(ev);
        if (now && !was_evading[live[i]][s]) {
          (s == 0 ? m.trainee_evasions : m.trainer_evasions) += 1;
          (s == 0 ? m.trainee_evasion_range : m.trainer_evasion_range) += ev.separation_m;
        }
        was_evading[live[i]][s] = now;
      }
      if (!e.done()) continue;
      const Termination t = e.termination();
      const int c = static_cast<int>(t);
      if (c >= 1 && c <= 7) ++m.cases[c - 1];
      if (t == Termination::kTrainerCrash || t == Termination::kTraineeInterdicts) {
        ++m.wins;
      } else if (t == Termination::kTraineeCrash || t == Termination::kTrainerInterdicts) {
        ++m.losses;
      } else {
        ++m.draws;
      }
      const double sep = (e.world().state(0).p_WB - e.world().state(1).p_WB).norm();
      if (t == Termination::kTraineeInterdicts || t == Termination::kBothInterdict) {
        ++m.trainee_kills;
        m.trainee_kills_behind += FromBehind(e, 0, 1);
        m.trainee_kill_separation += sep;
      }
      if (t == Termination::kTrainerInterdicts || t == Termination::kBothInterdict) {
        ++m.trainer_kills;
        m.trainer_kills_behind += FromBehind(e, 1, 0);
        m.trainer_kill_separation += sep;
      }
      m.ticks += e.tick();
    }
  }
  return m;
}

TournamentResult RunTournament(std::vector<Player*> players, std::vector<std::vector<int>> past,
                               const env::dogfight::DogfightConfig& config,
                               const TournamentOptions& o) {
  const int np = static_cast<int>(players.size());
  ThrowUnless(np >= 2, "a tournament needs at least 2 players, got {}", np);
  ThrowUnless(o.episodes_per_pair >= 2 && o.episodes_per_pair % 2 == 0,
              "--episodes must be a positive even number (half with swapped sides), got {}",
              o.episodes_per_pair);
  ThrowUnless(past.size() == players.size(), "tournament: one past list per player");
  env::dogfight::DogfightConfig ec = config;
  ec.generation = o.generation;
  TournamentResult r;
  for (Player* p : players) r.players.push_back(p->name());
  r.past = past;
  auto square = [np](auto v) { return std::vector(np, std::vector(np, v)); };
  r.wins = r.losses = r.draws = square(int64_t{0});
  r.cases = square(std::array<int64_t, 7>{});
  std::vector<std::vector<int64_t>> trainer_rule_wins = square(int64_t{0});
  std::vector<int64_t> kills(np, 0), behind(np, 0), ticks(np, 0), games(np, 0);
  std::vector<double> kill_sep(np, 0);
  std::vector<int64_t> evasions(np, 0);
  std::vector<double> evasion_range(np, 0);
  for (int i = 0; i < np; ++i) {
    for (int j = 0; j < np; ++j) {
      if (i == j) continue;
      const MatchStats m =
          PlayMatch(*players[i], *players[j], ec, o.episodes_per_pair,
                    HashCombine(o.seed, static_cast<uint64_t>(i) * 1000003 + j));
      r.wins[i][j] = m.wins;
      r.losses[i][j] = m.losses;
      r.draws[i][j] = m.draws;
      r.cases[i][j] = m.cases;
      trainer_rule_wins[i][j] = m.wins;  // draws are the trainer's under training rules
      kills[i] += m.trainee_kills;
      behind[i] += m.trainee_kills_behind;
      kill_sep[i] += m.trainee_kill_separation;
      kills[j] += m.trainer_kills;
      behind[j] += m.trainer_kills_behind;
      kill_sep[j] += m.trainer_kill_separation;
      evasions[i] += m.trainee_evasions;
      evasion_range[i] += m.trainee_evasion_range;
      evasions[j] += m.trainer_evasions;
      evasion_range[j] += m.trainer_evasion_range;
      ticks[i] += m.ticks;
      ticks[j] += m.ticks;
      games[i] += o.episodes_per_pair;
      games[j] += o.episodes_per_pair;
    }
  }
  const double per_pair = o.episodes_per_pair;
  for (int i = 0; i < np; ++i) {
    double won = 0, drawn = 0, played = 0;
    for (int j = 0; j < np; ++j) {
      if (i == j) continue;
      won += r.wins[i][j] + r.losses[j][i];  // i's wins in both seats
      drawn += r.draws[i][j] + r.draws[j][i];
      played += 2 * per_pair;
    }
    r.score.push_back(played > 0 ? (won + 0.5 * drawn) / played : NAN);
    double s = 0;
    for (int j : past[i]) s += trainer_rule_wins[i][j] / per_pair;
    r.vs_past_win_rate.push_back(past[i].empty() ? NAN : s / static_cast<double>(past[i].size()));
    r.kills.push_back(kills[i]);
    r.kills_from_behind.push_back(kills[i] > 0 ? static_cast<double>(behind[i]) / kills[i] : NAN);
    r.kill_separation_m.push_back(kills[i] > 0 ? kill_sep[i] / kills[i] : NAN);
    r.episode_length.push_back(games[i] > 0 ? static_cast<double>(ticks[i]) / games[i] : NAN);
    r.evasions.push_back(evasions[i]);
    r.evasive_range_m.push_back(evasions[i] > 0 ? evasion_range[i] / evasions[i] : NAN);
  }

  // Bradley–Terry on the 400-point scale: maximise Σ s_ij log σ(d) + (n − s_ij) log σ(−d),
  // d = (R_i − R_j) ln10 / 400, by gradient ascent (the problem is concave).
  const auto fit = [&](const std::vector<std::vector<double>>& score) {
    std::vector<double> R(np, 0.0), g(np);
    const double k = std::log(10.0) / 400.0;
    for (int it = 0; it < 2000; ++it) {
      std::fill(g.begin(), g.end(), 0.0);
      for (int i = 0; i < np; ++i) {
        for (int j = 0; j < np; ++j) {
          if (i == j) continue;
          // Both seatings count: i vs j in i's seat and j vs i in j's seat.
          const double p = 1.0 / (1.0 + std::exp(-k * (R[i] - R[j])));
          g[i] += score[i][j] - per_pair * p;
          g[j] -= score[i][j] - per_pair * p;
        }
      }
      double step = 0;
      for (int i = 0; i < np; ++i) {
        // Light ridge toward 0 keeps unbeaten / winless players finite.
        const double d = 8.0 * (g[i] - 1e-3 * R[i]) / (per_pair * np);
        R[i] += d;
        step = std::max(step, std::abs(d));
      }
      if (step < 1e-6) break;
    }
    int anchor = -1;
    for (int i = 0; i < np; ++i) {
      if (players[i]->name() == "random") anchor = i;
    }
    double shift = 0;
    if (anchor >= 0) {
      shift = R[anchor];
    } else {
      for (double x : R) shift += x / np;
    }
    for (double& x : R) x -= shift;
    return R;
  };
  std::vector<std::vector<double>> score(np, std::vector<double>(np, 0.0));
  for (int i = 0; i < np; ++i) {
    for (int j = 0; j < np; ++j) {
      if (i != j) score[i][j] = r.wins[i][j] + 0.5 * r.draws[i][j];
    }
  }
  r.elo = fit(score);
  // Bootstrap: resample each ordered pair's episodes (multinomial over win/draw/loss).
  std::vector<std::vector<double>> samples(np);
  Rng rng(o.seed, 0xE10'0000ull);
  for (int b = 0; b < o.bootstrap; ++b) {
    std::vector<std::vector<double>> s(np, std::vector<double>(np, 0.0));
    for (int i = 0; i < np; ++i) {
      for (int j = 0; j < np; ++j) {
        if (i == j) continue;
        const double pw = r.wins[i][j] / per_pair, pd = r.draws[i][j] / per_pair;
        for (int e = 0; e < o.episodes_per_pair; ++e) {
          const double u = rng.Uniform();
          s[i][j] += u < pw ? 1.0 : (u < pw + pd ? 0.5 : 0.0);
        }
      }
    }
    const std::vector<double> R = fit(s);
    for (int i = 0; i < np; ++i) samples[i].push_back(R[i]);
  }
  for (int i = 0; i < np; ++i) {
    auto& v = samples[i];
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) {
      return v.empty() ? NAN : v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
    };
    r.elo_low.push_back(at(0.025));
    r.elo_high.push_back(at(0.975));
  }
  return r;
}

namespace {

// A finite number, or null (JSON has no NaN).
nlohmann::json Num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace

SuccessionResult RunSuccession(std::vector<Player*> players, const std::vector<int>& generation,
                               const std::vector<std::vector<int>>& past,
                               const env::dogfight::DogfightConfig& config,
                               const TournamentOptions& o) {
  const int np = static_cast<int>(players.size());
  ThrowUnless(generation.size() == players.size() && past.size() == players.size(),
              "succession: one generation and one past list per player");
  ThrowUnless(o.episodes_per_pair >= 2 && o.episodes_per_pair % 2 == 0,
              "--episodes must be a positive even number (half with swapped sides), got {}",
              o.episodes_per_pair);
  // Seeds apart from the tournament's (same i, j there): a different draw of spawns.
  auto seed = [&](int i, int j, int arena) {
    return HashCombine(HashCombine(o.seed, 0x5CC5'0000ull + static_cast<uint64_t>(arena)),
                       static_cast<uint64_t>(i) * 1000003 + j);
  };
  SuccessionResult r;
  for (int i = 0; i < np; ++i) {
    const int n = generation[i];
    if (n < 2) continue;
    env::dogfight::DogfightConfig ec = config;
    ec.generation = n;
    const double per = o.episodes_per_pair;
    double past_sum = 0;
    for (int k : past[i]) past_sum += PlayMatch(*players[i], *players[k], ec, o.episodes_per_pair,
                                                seed(i, k, n)).wins / per;
    const double vs_past = past[i].empty() ? NAN : past_sum / static_cast<double>(past[i].size());
    for (int j = 0; j < np; ++j) {
      if (generation[j] != n - 1) continue;
      const MatchStats ij = PlayMatch(*players[i], *players[j], ec, o.episodes_per_pair, seed(i, j, n));
      const MatchStats ji = PlayMatch(*players[j], *players[i], ec, o.episodes_per_pair, seed(j, i, n));
      SuccessionRow row;
      row.player = players[i]->name();
      row.predecessor = players[j]->name();
      row.generation = n;
      row.episodes = o.episodes_per_pair;
      row.wins = ij.wins + ji.losses;
      row.losses = ij.losses + ji.wins;
      row.draws = ij.draws + ji.draws;
      for (int c = 4; c < 7; ++c) row.interdictions += ij.cases[c] + ji.cases[c];
      row.score = (row.wins + 0.5 * row.draws) / (2.0 * per);
      row.vs_predecessor_win_rate = ij.wins / per;
      row.vs_past_win_rate = vs_past;
      r.rows.push_back(row);
    }
  }
  return r;
}

std::string SuccessionResult::Csv() const {
  std::string s =
      "player,predecessor,generation,episodes,wins,losses,draws,interdictions,score,"
      "vs_predecessor_win_rate,vs_past_win_rate\n";
  for (const auto& w : rows) {
    s += fmt::format("{},{},{},{},{},{},{},{},{:.4f},{:.4f},{:.4f}\n", w.player, w.predecessor,
                     w.generation, w.episodes, w.wins, w.losses, w.draws, w.interdictions, w.score,
                     w.vs_predecessor_win_rate, w.vs_past_win_rate);
  }
  return s;
}

nlohmann::json SuccessionResult::ToJson() const {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& w : rows) {
    a.push_back({{"player", w.player},
                 {"predecessor", w.predecessor},
                 {"generation", w.generation},
                 {"episodes_per_seat", w.episodes},
                 {"wins", w.wins},
                 {"losses", w.losses},
                 {"draws", w.draws},
                 {"interdictions", w.interdictions},
                 {"score", Num(w.score)},
                 {"vs_predecessor_win_rate", Num(w.vs_predecessor_win_rate)},
                 {"vs_past_win_rate", Num(w.vs_past_win_rate)}});
  }
  return a;
}

nlohmann::json TournamentResult::ToJson() const {
  nlohmann::json ps = nlohmann::json::array();
  for (size_t i = 0; i < players.size(); ++i) {
    ps.push_back({{"name", players[i]},
                  {"elo", Num(elo[i])},
                  {"elo_95", {Num(elo_low[i]), Num(elo_high[i])}},
                  {"score", Num(score[i])},
                  {"vs_past_win_rate", Num(vs_past_win_rate[i])},
                  {"kills", kills[i]},
                  {"kills_from_behind", Num(kills_from_behind[i])},
                  {"kill_separation_m", Num(kill_separation_m[i])},
                  {"episode_length_ticks", Num(episode_length[i])},
                  {"evasions", evasions[i]},
                  {"evasive_range_m", Num(evasive_range_m[i])}});
  }
  return {{"players", ps}, {"wins", wins}, {"losses", losses}, {"draws", draws}};
}

std::string TournamentResult::PairsCsv() const {
  std::string s = "trainee,trainer,episodes,wins,losses,draws";
  for (int c = 1; c <= 7; ++c) s += fmt::format(",case_{}", c);
  s += "\n";
  for (size_t i = 0; i < players.size(); ++i) {
    for (size_t j = 0; j < players.size(); ++j) {
      if (i == j) continue;
      s += fmt::format("{},{},{},{},{},{}", players[i], players[j],
                       wins[i][j] + losses[i][j] + draws[i][j], wins[i][j], losses[i][j],
                       draws[i][j]);
      for (int c = 0; c < 7; ++c) s += fmt::format(",{}", cases[i][j][c]);
      s += "\n";
    }
  }
  return s;
}

std::string TournamentResult::PlayersCsv() const {
  std::string s =
      "player,elo,elo_low,elo_high,score,vs_past_win_rate,kills,kills_from_behind,"
      "kill_separation_m,episode_length_ticks,evasions,evasive_range_m\n";
  for (size_t i = 0; i < players.size(); ++i) {
    s += fmt::format("{},{:.1f},{:.1f},{:.1f},{:.4f},{:.4f},{},{:.4f},{:.2f},{:.1f},{},{:.2f}\n",
                     players[i], elo[i], elo_low[i], elo_high[i], score[i],
                     vs_past_win_rate[i], kills[i], kills_from_behind[i], kill_separation_m[i],
                     episode_length[i], evasions[i], evasive_range_m[i]);
  }
  return s;
}

}  // namespace counterswarm::rl::league
