#include "counterswarm/env/perimeter/perimeter_replay.h"

#include <sstream>
#include <vector>

#include "counterswarm/common/config.h"
#include "counterswarm/io/replay.h"

namespace counterswarm::env::perimeter {

namespace {

nlohmann::json ConfigJson(const PerimeterConfig& config) {
  std::ostringstream os;
  os << toml::json_formatter{config::ToTable(config)};
  return nlohmann::json::parse(os.str());
}

void AddFrame(io::ReplayWriter* w, const PerimeterArena& arena, std::vector<double>* pos,
              std::vector<double>* alive) {
  const int D = arena.num_defenders(), A = arena.num_attackers();
  for (int i = 0; i < D; ++i) {
    (*pos)[2 * i] = arena.defender_x()[i];
    (*pos)[2 * i + 1] = arena.defender_y()[i];
    (*alive)[i] = 1.0;
  }
  for (int j = 0; j < A; ++j) {
    (*pos)[2 * (D + j)] = arena.attacker_x()[j];
    (*pos)[2 * (D + j) + 1] = arena.attacker_y()[j];
    (*alive)[D + j] = arena.attacker_alive()[j] ? 1.0 : 0.0;
  }
  w->BeginFrame(arena.time_s());
  w->Set("position", *pos);
  w->Set("alive", *alive);
}

}  // namespace

EpisodeStats RecordPerimeterReplay(const PerimeterConfig& config, uint64_t seed,
                                   const PerimeterPolicy& policy,
                                   const std::filesystem::path& out) {
  ThrowUnless(static_cast<bool>(policy), "RecordPerimeterReplay: policy must be callable");
  PerimeterArena arena(config);
  Rng rng(seed, 0);
  arena.Reset(rng);
  const int D = arena.num_defenders(), A = arena.num_attackers();
  std::vector<io::ReplayAgent> agents;
  const double radius = 0.5 * config.interdiction_radius_m;
  for (int i = 0; i < D; ++i) agents.push_back({i, 0, "defender", radius});
  for (int j = 0; j < A; ++j) agents.push_back({D + j, 1, "attacker", radius});
  io::ReplayWriter w("perimeter", config.dt_s, seed, std::move(agents));
  w.AddChannel("position", 2);
  w.AddChannel("alive", 1);
  w.SetConfig(ConfigJson(config));
  w.SetScene({{"region_radius_m", config.RegionRadius()},
              {"interdiction_radius_m", config.interdiction_radius_m},
              {"defender_spawn_center", {0.0, 0.0}},
              {"defender_spawn_radius_m", config.SpawnRadius(D)},
              {"attacker_spawn_center", {arena.attacker_spawn_x(), arena.attacker_spawn_y()}},
              {"attacker_spawn_radius_m", config.SpawnRadius(A)},
              {"attacker_strategy", config.attackers.strategy}});
  std::vector<double> pos(2 * static_cast<size_t>(D + A)), alive(D + A);
  std::vector<float> actions(2 * static_cast<size_t>(D), 0.f);
  AddFrame(&w, arena, &pos, &alive);
  StepResult r;
  while (!arena.done()) {
    std::fill(actions.begin(), actions.end(), 0.f);
    policy(arena, actions.data());
    r = arena.Step(actions);
    AddFrame(&w, arena, &pos, &alive);
    for (const Interdiction& x : arena.interdictions()) {
      w.AddEvent({{"type", "interdiction"}, {"defender", x.defender}, {"attacker", x.attacker}});
    }
  }
  EpisodeStats s;
  s.team_reward = arena.episode_team_reward();
  s.length = arena.tick();
  s.extra[kInterdictionsStat] = arena.episode_interdictions();
  s.win = r.win;
  s.loss = r.loss;
  s.env = 0;
  w.SetOutcome({{"result", r.win ? "win" : (r.loss ? "loss" : "truncated")},
                {"team_reward", s.team_reward},
                {"interdictions", arena.episode_interdictions()},
                {"length", s.length},
                {"attackers_left", arena.num_alive_attackers()}});
  w.Save(out);
  return s;
}

}  // namespace counterswarm::env::perimeter
