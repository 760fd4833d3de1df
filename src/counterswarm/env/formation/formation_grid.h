// The case-study benchmark: every (radio model, N) cell over seeded trials, in parallel.
//
// Trial t of cell (model, N) uses seed TrialSeed(seed, N, t): the same spawn for every
// model, so models are compared on identical starts (common random numbers). Trials are
// independent tasks pulled by the pool's workers, biggest first; each result is written to
// its own slot, so the numbers do not depend on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/formation/formation.h"

namespace counterswarm::env::formation {

/// Mean, sample standard deviation and median of a set of numbers (NaN when empty).
struct Stats {
  int count = 0;
  double mean = 0, std = 0, median = 0;
};
Stats Summarize(std::vector<double> values);

/// What to run.
struct GridSpec {
  std::vector<comms::RadioConfig> radios;  // one row of cells per radio
  std::vector<int> agents;                 // one column per swarm size
  int trials = 100;
  uint64_t seed = 1;
  FormationConfig base;  // everything but agents and radio
};

/// Results of one (model, N) cell. Non-converged trials are counted, excluded from the
/// round statistics and reported separately.
struct CellStats {
  std::string model;  // RadioLabel
  int agents = 0;
  int trials = 0;
  int converged = 0;
  int not_converged = 0;
  Stats rounds;                     // converged trials only
  double rounds_capped_mean = 0;    // all trials, non-converged counted as max_rounds
  Stats ols_residual;               // all trials (final state)
  double ols_residual_converged_mean = 0;      // NaN when none converged
  double ols_residual_not_converged_mean = 0;  // NaN when all converged
  Stats orth_residual;              // all trials
  double in_degree_mean = 0;        // messages heard per agent per round
  double trial_seconds_mean = 0;    // wall time per trial on one thread, s
};

/// The seed of trial `trial` of swarm size `agents`.
uint64_t TrialSeed(uint64_t seed, int agents, int trial);

/// Runs the grid; `progress(done, total)` is called from the calling thread now and then.
/// Cells come back model-major (radios[0] x agents..., radios[1] x ...).
std::vector<CellStats> RunGrid(const GridSpec& spec, ThreadPool* pool,
                               const std::function<void(int64_t, int64_t)>& progress = {});

/// The results as CSV (header + one row per cell); columns documented in docs/formation.md.
std::string GridCsv(const std::vector<CellStats>& cells);

}  // namespace counterswarm::env::formation
