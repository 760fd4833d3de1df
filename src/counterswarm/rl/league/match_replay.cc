#include "counterswarm/rl/league/match_replay.h"

#include <vector>

#include "counterswarm/common/check.h"
#include "counterswarm/env/dogfight/dogfight_env.h"
#include "counterswarm/io/replay.h"
#include "counterswarm/rl/league/arena_observation.h"

namespace counterswarm::rl::league {

using env::dogfight::DogfightEnv;
using env::dogfight::Termination;

nlohmann::json WriteMatchReplay(Player& a, Player& b, const env::dogfight::DogfightConfig& config,
                                uint64_t seed, bool swap_sides, const std::filesystem::path& path) {
  DogfightEnv env(config);
  Rng rng(seed, 0);
  env.Reset(rng);
  if (swap_sides) env.Reset(rng);
  const env::EnvSpec& spec = env.spec();
  const int ad = spec.action.dim;
  ArenaObservation obs(spec);
  const int od = obs.dim();
  const double r = env.world().airframe(0).collision_radius_m;
  io::ReplayWriter w("dogfight", env.world().tick_s(), seed,
                     {{0, 0, "quadrotor", r}, {1, 1, "quadrotor", r}});
  for (const auto& [name, dim] : std::vector<std::pair<std::string, int>>{
           {"position", 3}, {"orientation", 4}, {"velocity", 3}, {"health", 1}, {"locking", 1},
           {"alive", 1}}) {
    w.AddChannel(name, dim);
  }
  const auto& scene = env.world().scene();
  w.SetScene({{"ground_z", scene.ground_z},
              {"bounds",
               {{scene.bounds_min_W.x(), scene.bounds_min_W.y(), scene.bounds_min_W.z()},
                {scene.bounds_max_W.x(), scene.bounds_max_W.y(), scene.bounds_max_W.z()}}},
              {"cone_length_m", env.row().cone_length_m},
              {"cone_radius_m", env.row().cone_radius_m},
              {"cone_axis", config.cone_axis},
              {"agent_names", {a.name(), b.name()}}});
  auto frame = [&] {
    w.BeginFrame(env.world().time_s());
    std::vector<double> p, q, v, h, l, alive;
    for (int i = 0; i < 2; ++i) {
      const auto& x = env.world().state(i);
      p.insert(p.end(), {x.p_WB.x(), x.p_WB.y(), x.p_WB.z()});
      q.insert(q.end(), {x.q_WB.w(), x.q_WB.x(), x.q_WB.y(), x.q_WB.z()});
      v.insert(v.end(), {x.v_WB.x(), x.v_WB.y(), x.v_WB.z()});
      h.push_back(env.health(i));
      l.push_back(env.locking(i) ? 1.0 : 0.0);
      alive.push_back(env.crashed(i) ? 0.0 : 1.0);
    }
    w.Set("position", p);
    w.Set("orientation", q);
    w.Set("velocity", v);
    w.Set("health", h);
    w.Set("locking", l);
    w.Set("alive", alive);
  };
  frame();
  Rng noise(seed, 0xA7C4'0000ull);
  std::vector<float> oa(od), ob(od), aa(ad), ab(ad), act(2 * ad);
  while (!env.done()) {
    obs.Write(env, oa.data(), ob.data());
    a.Act(oa, 1, noise, aa);
    b.Act(ob, 1, noise, ab);
    std::copy(aa.begin(), aa.end(), act.begin());
    std::copy(ab.begin(), ab.end(), act.begin() + ad);
    env.Step(act);
    frame();
  }
  const Termination t = env.termination();
  const double now = env.world().time_s();
  const int victor = env::dogfight::Victor(t);
  if (env::dogfight::IsConfrontation(t)) {
    w.AddEvent({{"type", "interdiction"}, {"agent", victor}, {"other", 1 - victor}, {"t", now}});
  } else if (t == Termination::kTrainerCrash || t == Termination::kTraineeCrash) {
    w.AddEvent({{"type", "crash"}, {"agent", t == Termination::kTrainerCrash ? 1 : 0}, {"t", now}});
  } else {
    w.AddEvent({{"type", t == Termination::kTimeOut ? "time_out" : "separation"}, {"t", now}});
  }
  const nlohmann::json outcome = {{"case", static_cast<int>(t)},
                                  {"case_name", env::dogfight::TerminationName(t)},
                                  {"winner", victor == 0 ? "trainee" : "trainer"},
                                  {"trainee", a.name()},
                                  {"trainer", b.name()},
                                  {"ticks", env.tick()}};
  w.SetOutcome(outcome);
  w.Save(path);
  return outcome;
}

}  // namespace counterswarm::rl::league
