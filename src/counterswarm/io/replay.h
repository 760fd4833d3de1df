// Replays: recorded episodes for the viewer and for divergence checks (DESIGN.md §5,
// docs/formats.md). JSON, versioned, frames stored column-wise:
//
//   { "format": "counterswarm-replay", "version": "1.1", "env": "fly", "dt": 0.02,
//     "seed": 7, "config": {...}, "scene": {...},
//     "agents": [ {"id": 0, "team": 0, "kind": "quadrotor", "radius": 0.2}, ... ],
//     "channels": {"position": 3, "orientation": 4, "alive": 1},   // values per agent
//     "frames": { "count": F, "t": [F times],
//                 "position": [[N*3 numbers of frame 0], [frame 1], ...], ... },
//     "events": [[events of frame 0], ...],     // each event an object with "type"
//     "links": [[[senders agent 0 heard in frame 0], [agent 1's], ...], ...],  // (1.2) optional
//     "outcome": {...},
//     "run": {"wall_time_s": ..., ...} }        // run-dependent: not part of determinism
//
// Everything but "run" depends only on the config and the seed: two runs of the same seed
// write identical frames, events and outcome (frame values are rounded to float32).
// One flat array per channel per frame keeps a 1000-agent, 2000-frame replay compact and
// fast to load. The reader rejects a wrong format, a newer major version or inconsistent
// lengths with an Error naming what is wrong.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace counterswarm::io {

inline constexpr const char* kReplayFormat = "counterswarm-replay";
inline constexpr int kReplayMajorVersion = 1;
// 1.1: "run"; 1.2: optional "links". A replay without links is written as 1.1 (nothing in
// it needs 1.2, and existing files and tests stay byte for byte the same).
inline constexpr int kReplayMinorVersion = 2;

/// One agent of a replay.
struct ReplayAgent {
  int id = 0;
  int team = 0;
  std::string kind;     // e.g. "quadrotor", "defender", "attacker", "agent"
  double radius = 0.0;  // m, for drawing
};

/// An in-memory replay; ReplayWriter builds one, LoadReplay reads one.
struct Replay {
  std::string env;
  double dt = 0.0;  // s between frames
  uint64_t seed = 0;
  nlohmann::json config = nlohmann::json::object();
  nlohmann::json scene = nlohmann::json::object();
  std::vector<ReplayAgent> agents;
  std::map<std::string, int> channels;                      // name -> values per agent
  std::vector<double> t;                                    // (frames)
  std::map<std::string, std::vector<std::vector<double>>> frames;  // name -> frame -> flat
  std::vector<nlohmann::json> events;                       // (frames) arrays of events
  // Who heard whom: links[frame][agent] = the agent indices whose messages it received in
  // that frame (radio envs that record them); empty when the replay has none.
  std::vector<std::vector<std::vector<int32_t>>> links;
  nlohmann::json outcome = nlohmann::json::object();
  // Run-dependent values (wall time, real-time factor): outside the deterministic part.
  nlohmann::json run = nlohmann::json::object();

  int64_t num_frames() const { return static_cast<int64_t>(t.size()); }
  nlohmann::json ToJson() const;
};

/// Builds a replay frame by frame.
class ReplayWriter {
 public:
  ReplayWriter(std::string env, double dt, uint64_t seed, std::vector<ReplayAgent> agents);
  /// Declares a channel with `dim` values per agent; all channels before the first frame.
  void AddChannel(const std::string& name, int dim);
  void SetConfig(nlohmann::json config) { replay_.config = std::move(config); }
  void SetScene(nlohmann::json scene) { replay_.scene = std::move(scene); }
  /// Starts a frame at time t; every declared channel must then be set once.
  void BeginFrame(double t);
  /// Sets channel `name` of the current frame: agents × dim values.
  void Set(const std::string& name, std::span<const double> values);
  /// Adds an event (an object with at least "type") to the current frame.
  void AddEvent(nlohmann::json event);
  /// Sets the current frame's links: per agent, the agent indices it heard. Either every
  /// frame has links (set once each, from the first) or none.
  void SetLinks(std::vector<std::vector<int32_t>> heard);
  void SetOutcome(nlohmann::json outcome) { replay_.outcome = std::move(outcome); }
  void SetRun(nlohmann::json run) { replay_.run = std::move(run); }
  /// Checks completeness and writes the replay atomically.
  void Save(const std::filesystem::path& path) const;
  const Replay& replay() const { return replay_; }

 private:
  Replay replay_;
};

/// Validates and converts parsed JSON into a Replay; throws Error on any inconsistency.
Replay ReplayFromJson(const nlohmann::json& j);
/// Reads and validates a replay file.
Replay LoadReplay(const std::filesystem::path& path);

}  // namespace counterswarm::io
