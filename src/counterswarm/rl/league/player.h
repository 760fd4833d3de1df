// The policies a dogfight league and its tournament pit against each other: the uniform
// random actor (generation 0), a frozen SAC actor (a generation's checkpoint) and the
// scripted pilot (baselines/dogfight_pilot.h). A Player maps n flat observations (the
// env's 16 numbers, own-first) to n actions in [−1, 1], batched, drawing any noise from
// the Rng it is given (so a seeded match is reproducible).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "counterswarm/common/rng.h"
#include "counterswarm/env/dogfight/dogfight_config.h"
#include "counterswarm/fused/sac.h"

namespace counterswarm::rl::league {

class Player {
 public:
  virtual ~Player() = default;
  /// Label in tables ("random", "scripted", "g3", ...).
  virtual const std::string& name() const = 0;
  /// n observations (n × obs_dim) → n actions (n × 4, in [−1, 1]).
  virtual void Act(std::span<const float> obs, int64_t n, Rng& rng, std::span<float> actions) = 0;
};

/// Actions uniform in [−1, 1] per component and tick (the thesis's generation 0).
std::unique_ptr<Player> MakeRandomPlayer(std::string name = "random");

/// The scripted pilot flying in arenas of `env`.
std::unique_ptr<Player> MakeScriptedPlayer(const env::dogfight::DogfightConfig& env,
                                           std::string name = "scripted");

/// A frozen copy of `learner`'s actor: tanh(μ) when `deterministic`, else tanh(μ + σ·ε).
std::unique_ptr<Player> MakeActorPlayer(const fused::SacLearner& learner, bool deterministic,
                                        std::string name);

/// A frozen actor from a SAC checkpoint file (a generation's policy.ckpt or any trainer
/// checkpoint of kind "sac"). Throws Error naming the file when it is missing, corrupt, of
/// another kind, or its networks do not take `obs_dim` → `act_dim`.
std::unique_ptr<Player> LoadActorPlayer(const std::filesystem::path& path, int obs_dim,
                                        int act_dim, bool deterministic, std::string name);

}  // namespace counterswarm::rl::league
