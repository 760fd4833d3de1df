// Recording perimeter episodes as replays for the viewer (docs/formats.md, env "perimeter").
//
// Channels: "position" (dim 2, m, region centre at the origin) and "alive" (dim 1, 1/0);
// agents: defenders first (team 0, kind "defender", ids 0..D−1), then attackers (team 1,
// kind "attacker", ids D..D+A−1), radius = interdiction radius / 2 for drawing. Frame 0 is
// the spawn; one frame per tick after that. Events: {"type": "interdiction", "defender": i,
// "attacker": j} (j = attacker index, its agent id is D + j). Scene: region_radius_m,
// interdiction_radius_m, defender/attacker spawn centres and radii. Outcome: "result"
// ("win" | "loss" | "truncated"), team_reward, interdictions, length.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>

#include "counterswarm/env/perimeter/perimeter_arena.h"
#include "counterswarm/env/perimeter/perimeter_env.h"

namespace counterswarm::env::perimeter {

/// A decision rule for all defenders of one arena: fills actions (D × 2).
using PerimeterPolicy = std::function<void(const PerimeterArena&, float* actions)>;

/// Plays one episode (Reset with Rng(seed, 0)) under `policy` and writes the replay to
/// `out` atomically. Returns the episode's summary.
EpisodeStats RecordPerimeterReplay(const PerimeterConfig& config, uint64_t seed,
                                   const PerimeterPolicy& policy,
                                   const std::filesystem::path& out);

}  // namespace counterswarm::env::perimeter
