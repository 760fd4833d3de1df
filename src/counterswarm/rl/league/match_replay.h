// Replays of dogfight episodes (env "dogfight", docs/formats.md): one seeded episode of
// player a (trainee, agent 0) against player b (trainer, agent 1), every tick recorded.
//
// Channels: position 3 (m, ENU), orientation 4 (w, x, y, z), velocity 3 (m/s), health 1
// (points left), locking 1 (1 while this drone's cone holds the other), alive 1.
// Scene: ground_z, bounds, the cone's length and radius, the cone axis mode, agent_names.
// Events (on the last frame): the termination — {"type": "interdiction", "agent": victor,
// "other": victim} for cases 5–7, {"type": "crash", "agent"} for 1–2, {"type":
// "time_out"} / {"type": "separation"} for 3–4. Outcome: case (1–7), case name, winner
// ("trainee" | "trainer", the training rules), ticks.
#pragma once

#include <cstdint>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "counterswarm/env/dogfight/dogfight_config.h"
#include "counterswarm/rl/league/player.h"

namespace counterswarm::rl::league {

/// Plays one episode (spawn sides swapped when `swap_sides`) and writes its replay to
/// `path` atomically; returns the outcome object.
nlohmann::json WriteMatchReplay(Player& a, Player& b, const env::dogfight::DogfightConfig& env,
                                uint64_t seed, bool swap_sides, const std::filesystem::path& path);

}  // namespace counterswarm::rl::league
