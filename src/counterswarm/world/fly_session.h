// A scripted flight session, the engine of `counterswarm fly`: builds a World from
// settings, runs one MissionRunner per drone until every mission has finished (or the time
// limit), records a replay (docs/formats.md, env "fly") and optional camera snapshots, and
// returns a per-drone summary. apps/counterswarm/fly.cc adds the CLI and the run directory.
//
// The run's config (one TOML file, also what config.toml of the run directory holds) is the
// world settings (world/settings.h) plus two sections:
//   [fly]      session options (FlyOptions below)
//   [mission]  the mission script (world/mission.h); --mission FILE replaces it
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "counterswarm/world/mission.h"
#include "counterswarm/world/mission_runner.h"
#include "counterswarm/world/settings.h"

namespace counterswarm::world {

/// Options of a flight session ([fly]).
struct FlyOptions {
  double max_time_s = 180.0;     // s of simulated time before the session stops
  int replay_every_ticks = 2;    // record a replay frame every this many 50 Hz ticks (25 Hz)
  double spacing_m = 3.0;        // m, row spacing (along y) of the drones made by --drones N
  double camera_every_s = 5.0;   // s between camera snapshots of camera-enabled vehicles
                                 // (one more at the end); 0 = only at the end

  template <class V>
  void Visit(V& v) {
    v("max_time_s", max_time_s);
    v("replay_every_ticks", replay_every_ticks);
    v("spacing_m", spacing_m);
    v("camera_every_s", camera_every_s);
  }
  void Validate() const;
};

/// The whole config of a flight session.
struct FlyConfig {
  WorldSettings world;
  FlyOptions fly;
  Mission mission;

  template <class V>
  void Visit(V& v) {
    world.Visit(v);  // settings keys at the top level
    v.Section("fly", fly);
    v.Section("mission", mission);
  }
  void Validate() const;
};

/// Loads a fly config (settings keys, [fly], [mission]) from a file with "key=value"
/// overrides on top: strict, errors name FILE:LINE and the key (world/config_file.h). A
/// [mission] table without steps is an error (leave [mission] out for the built-in square).
FlyConfig LoadFlyConfig(const std::filesystem::path& path,
                        const std::vector<std::string>& overrides = {});
/// The same from overrides alone (no file): errors name "--set".
FlyConfig FlyConfigFromOverrides(const std::vector<std::string>& overrides);

/// Camera snapshots above this many pixels (1024 x 977) draw a warning from FlyWarnings:
/// ray casting costs about 0.65 us per pixel with the default map, so a 4096 x 4096
/// snapshot takes about 11 s (docs/world.md "Camera").
inline constexpr int64_t kCameraWarnPixels = 1'000'000;

/// Warnings about a valid but costly config, for `counterswarm fly` to print before it
/// flies: every enabled camera above kCameraWarnPixels, with the estimated time per
/// snapshot and the number of snapshots. Empty when there is nothing to say.
std::vector<std::string> FlyWarnings(const FlyConfig& config);

/// Replaces the vehicles by `n` copies of the first one (airframe, camera) in a row along y
/// centred on its start position, `spacing_m` apart, named drone0..drone{n-1}.
void MakeDroneRow(WorldSettings* settings, int n, double spacing_m);

/// Per-drone results of a session.
struct DroneSummary {
  std::string name;
  double distance_m = 0.0;     // m, path length flown (sum of per-tick displacements)
  double max_speed_mps = 0.0;  // m/s, largest |v| seen at a tick
  int crashes = 0;             // crash + out_of_bounds events
  std::array<double, 3> final_p_m = {0, 0, 0};  // m, final position
  int steps_succeeded = 0;
  int steps_total = 0;
  std::vector<StepOutcome> steps;  // per mission step: action, succeeded, timed_out, times
  bool completed = false;      // every mission step succeeded and no crash
};

/// Results of a session.
struct FlyResult {
  std::vector<DroneSummary> drones;
  double sim_time_s = 0.0;   // s simulated
  double wall_time_s = 0.0;  // s of wall-clock time for the simulation loop
  int64_t ticks = 0;
  bool all_completed = false;
  uint64_t state_hash = 0;   // World::StateHash() at the end (same seed: same hash)
  std::filesystem::path replay_path;             // replays/flight.json
  std::vector<std::filesystem::path> camera_files;  // camera/*.png
  /// Everything (meta.json's summary): OutcomeJson() plus wall_time_s and real_time_factor.
  nlohmann::json ToJson() const;
  /// The part that depends only on the config and seed (the replay's outcome): no wall time.
  nlohmann::json OutcomeJson() const;
};

/// "0x" and 16 hex digits (how fly prints and stores state hashes).
std::string HashHex(uint64_t hash);

/// Runs the session (after checking that no two vehicles' bodies overlap at their starts,
/// World::CheckNoDroneOverlaps); writes `out_dir`/replays/flight.json and, for camera-enabled vehicles,
/// `out_dir`/camera/<name>_t<seconds>_{depth,segmentation,depth_preview,segmentation_preview}.png.
/// `resolved_config` is stored in the replay header. Throws Error on bad config.
FlyResult RunFly(const FlyConfig& config, const std::filesystem::path& out_dir,
                 const nlohmann::json& resolved_config = nlohmann::json::object());

/// The scene as replay JSON: ground_z, boxes [[min],[max]], bounds.
nlohmann::json SceneToJson(const physics::Scene& scene);

}  // namespace counterswarm::world
