// The replay buffer of off-policy learners (SAC): a ring of the latest `capacity`
// transitions (s, a, r, s', done), stored sample-major in flat float arrays so a sampled
// batch is the contiguous layout fused::SacBatch reads. Sampling is uniform with
// replacement from an Rng the caller owns (deterministic for a seed). The whole buffer
// serialises to bytes for checkpoints (only the filled part is written).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "counterswarm/common/rng.h"
#include "counterswarm/fused/sac.h"

namespace counterswarm::rl::sac {

class ReplayBuffer {
 public:
  /// Throws Error for a capacity < 1 or dimensions < 1.
  ReplayBuffer(int64_t capacity, int obs_dim, int act_dim);

  int64_t capacity() const { return capacity_; }
  int64_t size() const { return size_; }
  /// Transitions added since construction (or the restored count).
  int64_t added() const { return added_; }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }

  /// Adds one transition, overwriting the oldest when full. `done` = terminal (no
  /// bootstrap); a time-limit truncation is not done (its s' is the final observation).
  void Add(std::span<const float> obs, std::span<const float> action, float reward,
           std::span<const float> next_obs, bool done);

  /// Draws n indices uniformly from the filled part into the batch arrays (resized) and
  /// returns the fused::SacBatch view of them. Throws Error when the buffer is empty.
  fused::SacBatch Sample(int64_t n, Rng& rng);

  /// The stored transitions as bytes (dimensions, counters, the filled rows in ring order).
  std::string Serialize() const;
  /// Restores from Serialize() bytes; throws Error on other dimensions or a corrupt size.
  void Deserialize(const std::string& bytes);

 private:
  int64_t capacity_;
  int obs_dim_, act_dim_;
  int64_t size_ = 0, next_ = 0, added_ = 0;
  std::vector<float> obs_, action_, reward_, next_obs_, done_;
  // The last sampled batch.
  std::vector<float> b_obs_, b_action_, b_reward_, b_next_obs_, b_done_;
};

}  // namespace counterswarm::rl::sac
