#include "counterswarm/env/perimeter/perimeter_env.h"

#include <limits>
#include <vector>

#include <fmt/format.h>

namespace counterswarm::env::perimeter {

EnvSpec MakeEnvSpec(const PerimeterConfig& config) {
  const PerimeterSpec s = MakeSpec(config);
  const auto& o = config.observation;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const std::string frame = o.absolute ? "relative to the region centre" : "relative to the observer";
  EnvSpec spec;
  spec.name = "perimeter";
  spec.description = fmt::format(
      "N-vs-N perimeter defense (thesis ch. 3): {} defenders keep {} attackers ({}) out of a "
      "region of radius {:g} m; 2-D point masses at {:g} m/s, one tick = {:g} s.",
      s.num_defenders, s.num_attackers, config.attackers.strategy, config.RegionRadius(),
      config.max_speed_mps, config.dt_s);
  spec.agents_per_env = s.num_defenders;
  spec.teams = {"defenders"};
  spec.team_of.assign(s.num_defenders, 0);
  const std::string unit = fmt::format("m / {:g}", o.scale_m);
  spec.obs.push_back({"self", FieldKind::kVector, {s.self_dim}, {-kInf, -kInf}, {kInf, kInf},
                      unit, "own position relative to the region centre", "", ""});
  ObsField mates{"mates", FieldKind::kSet, {s.max_mates, s.mate_dim}, {-kInf, -kInf},
                 {kInf, kInf}, unit,
                 fmt::format("teammate positions {}{}{}", frame,
                             o.radio_mates ? ", as last heard over the radio" : "",
                             o.mate_memory ? fmt::format("; then age / {:g} s", o.age_scale_s) : ""),
                 "mate_mask", "teammates"};
  if (s.mate_dim == 3) {
    mates.low.push_back(0.f);
    mates.high.push_back(kInf);
  }
  spec.obs.push_back(mates);
  spec.obs.push_back({"mate_mask", FieldKind::kMask, {s.max_mates}, {0.f}, {1.f}, "1",
                      "1 = teammate present (sensed / heard), 0 = padding", "", ""});
  spec.obs.push_back({"foes", FieldKind::kSet, {s.max_foes, s.foe_dim}, {-kInf, -kInf, 0.f},
                      {kInf, kInf, 1.f}, unit,
                      fmt::format("attacker positions {}, then alive flag", frame), "foe_mask",
                      "opponents"});
  spec.obs.push_back({"foe_mask", FieldKind::kMask, {s.max_foes}, {0.f}, {1.f}, "1",
                      "1 = attacker live and sensed, 0 = dead / padding", "", ""});
  spec.action = {s.action_dim, {-kInf, -kInf}, {kInf, kInf}, "max_speed * dt",
                 "desired displacement; |a| > 1 is scaled to 1, a non-finite component makes "
                 "the whole action zero"};
  spec.dt_s = config.dt_s;
  spec.max_ticks = config.max_ticks;
  spec.rewards = fmt::format(
      "every defender {:g} per tick; the interdicting defender {:g}; every defender {:g} on a "
      "win (no live attacker) and {:g} on a loss",
      config.rewards.tick, config.rewards.interdiction, config.rewards.win, config.rewards.loss);
  spec.terminations = fmt::format(
      "terminated on a loss (a live attacker within {:g} m of the centre) or a win; truncated "
      "at {} ticks",
      config.RegionRadius(), config.max_ticks);
  spec.episode_stats = {"interdictions"};
  spec.Validate();
  return spec;
}

PerimeterObsView AsPerimeterView(const ObsView& v) {
  return {v[kSelf], v[kMates], v[kMateMask], v[kFoes], v[kFoeMask]};
}

PerimeterEnv::PerimeterEnv(const PerimeterConfig& config)
    : arena_(config), spec_(MakeEnvSpec(config)) {}

StepOutcome PerimeterEnv::Step(std::span<const float> actions) {
  const StepResult r = arena_.Step(actions);
  return {r.terminated, r.truncated, r.win, r.loss};
}

void PerimeterEnv::WriteObservation(const ObsView& out) const {
  ThrowUnless(out.num_fields == kNumPerimeterFields,
              "perimeter observation view has {} fields, expected {}", out.num_fields,
              static_cast<int>(kNumPerimeterFields));
  arena_.WriteObservation(AsPerimeterView(out));
}

EpisodeStats PerimeterEnv::Episode() const {
  EpisodeStats s;
  s.team_reward = arena_.episode_team_reward();
  s.length = arena_.tick();
  s.win = arena_.last_result().win;
  s.loss = arena_.last_result().loss;
  s.extra[kInterdictionsStat] = arena_.episode_interdictions();
  return s;
}

BatchedEnv MakePerimeterBatch(const PerimeterConfig& config, int num_envs, uint64_t seed,
                              ThreadPool* pool) {
  ThrowUnless(num_envs >= 1, "perimeter batch: num_envs must be >= 1, got {}", num_envs);
  std::vector<std::unique_ptr<Env>> envs;
  envs.reserve(num_envs);
  for (int e = 0; e < num_envs; ++e) envs.push_back(std::make_unique<PerimeterEnv>(config));
  return BatchedEnv(std::move(envs), seed, pool);
}

const PerimeterArena& ArenaOf(const BatchedEnv& batch, int e) {
  return static_cast<const PerimeterEnv&>(batch.env(e)).arena();
}

}  // namespace counterswarm::env::perimeter
