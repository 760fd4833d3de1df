// The perimeter arena as an env-core client: PerimeterEnv adapts one PerimeterArena to the
// env::Env interface (spec = the env card of perimeter_arena.h), and MakePerimeterBatch
// builds the EnvPool-style batch of E arenas every trainer, eval and benchmark uses.
//
// Observation fields (in this order; D agents = the defenders, all on team 0):
//   self [2], mates [max_mates × mate_dim] + mate_mask [max_mates],
//   foes [max_foes × 3] + foe_mask [max_foes].
// Episode statistics: extra[0] = interdictions.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/core/batched_env.h"
#include "counterswarm/env/core/env.h"
#include "counterswarm/env/perimeter/perimeter_arena.h"
#include "counterswarm/env/perimeter/perimeter_config.h"

namespace counterswarm::env::perimeter {

/// Indices of the fields in the perimeter spec.
enum PerimeterField { kSelf = 0, kMates, kMateMask, kFoes, kFoeMask, kNumPerimeterFields };
/// Index of `interdictions` in EpisodeStats::extra.
inline constexpr int kInterdictionsStat = 0;

/// The env spec (card) of an arena with `config` (validates it).
EnvSpec MakeEnvSpec(const PerimeterConfig& config);

/// The arena's own view of an env-core ObsView laid out by MakeEnvSpec (no copy).
PerimeterObsView AsPerimeterView(const ObsView& view);

class PerimeterEnv final : public Env {
 public:
  explicit PerimeterEnv(const PerimeterConfig& config);

  const EnvSpec& spec() const override { return spec_; }
  void Reset(Rng& rng) override { arena_.Reset(rng); }
  StepOutcome Step(std::span<const float> actions) override;
  std::span<const float> rewards() const override { return arena_.rewards(); }
  void WriteObservation(const ObsView& out) const override;
  EpisodeStats Episode() const override;
  bool done() const override { return arena_.done(); }
  uint64_t StateHash() const override { return arena_.StateHash(); }
  int64_t sanitized_actions() const override { return arena_.sanitized_actions(); }

  const PerimeterArena& arena() const { return arena_; }
  PerimeterArena& arena() { return arena_; }

 private:
  PerimeterArena arena_;
  EnvSpec spec_;
};

/// E perimeter arenas with `config`, env e seeded Rng(seed, e), stepped on `pool` (may be
/// null). Throws Error for num_envs < 1 or an invalid config.
BatchedEnv MakePerimeterBatch(const PerimeterConfig& config, int num_envs, uint64_t seed,
                              ThreadPool* pool = nullptr);

/// Env e's arena of a batch built by MakePerimeterBatch.
const PerimeterArena& ArenaOf(const BatchedEnv& batch, int e);

}  // namespace counterswarm::env::perimeter
