// Caller-owned, contiguous buffers of a batch of E envs, laid out by the EnvSpec (zero-copy
// to libtorch and NumPy): field f is one (E × A × size(f)) float array, env-major, then
// agent-major. Views are spans, so every boundary can check sizes (CheckBuffers) instead of
// trusting raw pointers. BatchStorage owns a set of them (tests, eval, bindings).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "counterswarm/env/core/env.h"

namespace counterswarm::env {

struct BatchBuffers {
  std::vector<std::span<float>> obs;  // one per spec field: (E × A × size(f))
  std::span<float> reward;            // (E × A) reward of this step (0 after Reset)
  std::span<uint8_t> terminated;      // (E) this step ended the episode by its rules
  std::span<uint8_t> truncated;       // (E) this step hit the time limit
  // Optional (empty, or one per field): the LAST observation of episodes that ended this
  // step (rows of other envs untouched), for bootstrapping V(s_T) at truncation.
  std::vector<std::span<float>> final_obs;

  /// Env e's rows of `fields` as an ObsView (no checks; CheckBuffers first).
  static ObsView EnvView(const std::vector<std::span<float>>& fields, const EnvSpec& spec, int e);
};

/// Throws Error naming the buffer, its size and the expected size when `b` does not fit
/// `num_envs` envs of `spec`.
void CheckBuffers(const EnvSpec& spec, int num_envs, const BatchBuffers& b);

/// Owning storage for a batch (zero-initialised), optionally with final-observation buffers.
class BatchStorage {
 public:
  BatchStorage(const EnvSpec& spec, int num_envs, bool with_final_obs = true);
  const BatchBuffers& buffers() const { return buffers_; }
  std::span<const float> obs(int field) const { return buffers_.obs[field]; }
  std::span<const float> final_obs(int field) const { return buffers_.final_obs[field]; }
  std::span<const float> reward() const { return buffers_.reward; }
  std::span<const uint8_t> terminated() const { return buffers_.terminated; }
  std::span<const uint8_t> truncated() const { return buffers_.truncated; }

 private:
  std::vector<std::vector<float>> obs_, final_;
  std::vector<float> reward_;
  std::vector<uint8_t> terminated_, truncated_;
  BatchBuffers buffers_;
};

}  // namespace counterswarm::env
