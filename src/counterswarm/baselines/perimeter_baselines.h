// Scripted perimeter defenders and the evaluation loop that compares any policy with them.
//
// All baselines are CENTRALISED: they read the whole arena state (every attacker's position
// and velocity, every defender) and coordinate the assignment, which a decentralised
// learned policy cannot. They are the yardstick for the learners, not competitors.
//   random    : each action component uniform in [−1, 1] (the "untrained" reference).
//   greedy    : defenders pick targets in turn: each takes the live attacker nearest to it
//               that nobody has taken yet (pairs taken globally closest first); extra
//               defenders (more defenders than live attackers) take their nearest attacker;
//               each flies straight at its target's current position at max speed.
//   hungarian : optimal assignment minimising the sum of interception times (Hungarian
//               algorithm, O(n³)), where pairs that would meet only inside the region (or
//               never) carry a large penalty; then each defender flies to the interception
//               point of its target (constant-velocity intercept); spare defenders back up
//               on the attacker they can intercept soonest.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "counterswarm/common/rng.h"
#include "counterswarm/env/perimeter/perimeter_arena.h"
#include "counterswarm/env/perimeter/perimeter_replay.h"

namespace counterswarm::baselines {

using env::perimeter::PerimeterArena;
using env::perimeter::PerimeterConfig;
using env::perimeter::PerimeterPolicy;

/// Uniform random actions in [−1, 1]² per defender.
void RandomDefenders(const PerimeterArena& arena, Rng& rng, float* actions);
/// Greedy nearest-untargeted assignment, pure pursuit.
void GreedyDefenders(const PerimeterArena& arena, float* actions);
/// Hungarian optimal assignment on interception times, interception-point pursuit.
void HungarianDefenders(const PerimeterArena& arena, float* actions);

/// The baseline names accepted by MakeBaselinePolicy.
const std::vector<std::string>& BaselineNames();  // {"random", "greedy", "hungarian"}
/// A PerimeterPolicy for baseline `name` ("random" draws from Rng(seed)); throws Error on
/// an unknown name.
PerimeterPolicy MakeBaselinePolicy(const std::string& name, uint64_t seed = 0);

/// Mean results over seeded episodes.
struct EvalResult {
  int episodes = 0;
  double win_rate = 0.0;           // fraction of episodes won
  double mean_team_reward = 0.0;   // sum over defenders, mean over episodes
  double mean_interdictions = 0.0;
  double mean_length = 0.0;        // ticks
  double loss_rate = 0.0;          // fraction lost (1 − win − loss = truncated)
  double std_team_reward = 0.0;
};

/// Plays `episodes` episodes (episode k resets from Rng(seed, k)) under `policy`, single
/// threaded. Throws Error if episodes < 1.
EvalResult EvaluatePolicy(const PerimeterConfig& config, int episodes, uint64_t seed,
                          const PerimeterPolicy& policy);

}  // namespace counterswarm::baselines
