// The trainer loop every algorithm shares (PPO today; SAC and the self-play league next):
// it runs an Algorithm's iterations into a run directory, keeps the window of finished
// episodes, writes metrics.csv by column name, writes checkpoints through io/checkpoint
// (atomically, latest + periodic), prints the progress line, calls an optional periodic
// hook (evaluation), and resumes a run exactly.
//
// Resume is exact for the files: a checkpoint holds the metrics row written with it, so
// on --resume the loop drops every metrics row at or after the checkpoint's env steps and
// re-appends that row (no duplicate and no gap, whichever of the two writes a kill hit
// first). The algorithm restores its own state (parameters, optimizer, counters, schedules).
//
// metrics.csv columns: env_steps, agent_steps, iteration, episodes, team_reward, win_rate,
// loss_rate, <the env's episode statistics>, episode_length, window_episodes,
// <the algorithm's columns>, env_steps_per_s, agent_steps_per_s, rollout_s, update_s, wall_s.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "counterswarm/env/core/env.h"
#include "counterswarm/io/checkpoint.h"
#include "counterswarm/io/metrics_csv.h"

namespace counterswarm::rl {

/// Counts and timings of one iteration.
struct IterationInfo {
  int64_t env_steps = 0;    // env steps (ticks of one env) of this iteration
  int64_t agent_steps = 0;  // agent samples of this iteration
  double rollout_seconds = 0, update_seconds = 0;
};

/// The algorithm side of a training run.
class Algorithm {
 public:
  virtual ~Algorithm() = default;
  /// Names of the metric columns the algorithm fills in Iterate.
  virtual std::vector<std::string> MetricColumns() const = 0;
  /// One iteration (e.g. rollout + update); sets the algorithm's columns of `row`.
  virtual IterationInfo Iterate(io::MetricsRow* row) = 0;
  virtual int64_t env_steps() const = 0;
  virtual int64_t agent_steps() const = 0;
  virtual int64_t iteration() const = 0;
  virtual int64_t episodes() const = 0;
  /// Episodes finished since the last call, each with the env-step count when it ended.
  virtual std::vector<std::pair<int64_t, env::EpisodeStats>> TakeFinishedEpisodes() = 0;
  /// Adds the algorithm's sections to `checkpoint`.
  virtual void SaveTo(io::Checkpoint* checkpoint) const = 0;
  /// Restores from a checkpoint written by SaveTo (`what` names the file in errors).
  virtual void LoadFrom(const io::Checkpoint& checkpoint, const std::string& what) = 0;
};

struct TrainerOptions {
  std::string label;            // progress line, e.g. "perimeter train attention"
  std::string checkpoint_kind;  // e.g. "ppo"
  int64_t total_env_steps = 0;
  int64_t log_interval_env_steps = 0;         // a metrics row at least this often
  int64_t checkpoint_interval_env_steps = 0;  // periodic checkpoints (latest: every row)
  int64_t metrics_window_env_steps = 0;       // episodes of the latest N env steps
  std::vector<std::string> episode_stats;     // the env's EpisodeStats::extra names
  bool show_progress = true;
  // Called after every metrics row (e.g. a periodic evaluation); may be empty.
  std::function<void(const io::MetricsRow&)> on_row;
};

struct TrainSummary {
  int64_t env_steps = 0;
  double wall_seconds = 0;
  double final_team_reward = 0;  // mean team reward over the latest metrics window
  double final_win_rate = 0;
};

/// The metrics.csv columns for `options` and `algorithm` (see the header comment).
std::vector<std::string> TrainerColumns(const TrainerOptions& options,
                                        const std::vector<std::string>& algorithm_columns);

/// checkpoints/latest.ckpt of a run directory.
std::filesystem::path LatestCheckpoint(const std::filesystem::path& run_dir);
/// The newest checkpoint of a run directory: latest.ckpt, or latest.pt of runs written
/// before the checkpoint format (io/checkpoint.h) existed. Throws Error naming the folder.
std::filesystem::path FindLatestCheckpoint(const std::filesystem::path& run_dir);

/// Refuses to start over an existing run (without `resume`) or to resume without a
/// checkpoint; the messages say what to pass instead.
void CheckRunDirectory(const std::filesystem::path& out, bool resume);

/// The loop's own state in a checkpoint (section "trainer").
struct TrainerState {
  int64_t env_steps = 0;     // env steps of the checkpoint
  double wall_seconds = 0;   // training wall time up to it, s
  std::string metrics_line;  // the metrics.csv row written with it
};

/// Restores `algorithm` from `out`'s latest checkpoint and returns the loop's state
/// (pass it to RunTrainer). Throws Error for a missing, corrupt or foreign checkpoint.
TrainerState ResumeTrainer(Algorithm& algorithm, const TrainerOptions& options,
                           const std::filesystem::path& out);

/// Trains `algorithm` into `out` (metrics.csv, checkpoints/; config.toml and meta.json are
/// the caller's io::RunDir) up to options.total_env_steps. `resumed` is the state returned
/// by ResumeTrainer (null for a new run).
TrainSummary RunTrainer(Algorithm& algorithm, const TrainerOptions& options,
                        const std::filesystem::path& out, const TrainerState* resumed);

}  // namespace counterswarm::rl
