// One dogfight arena's observation as the players take it: the env writes its fields
// (2 agents × size each) into owned buffers, Write() concatenates them per agent into the
// flat layout every Player reads (spec field order, own-first). Shared by the tournament's
// matches and the match replays.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "counterswarm/env/core/env.h"

namespace counterswarm::rl::league {

class ArenaObservation {
 public:
  explicit ArenaObservation(const env::EnvSpec& spec) : spec_(&spec), fields_(spec.obs.size()) {
    view_.num_fields = static_cast<int>(spec.obs.size());
    for (size_t f = 0; f < spec.obs.size(); ++f) {
      fields_[f].assign(2 * spec.obs[f].size(), 0.f);
      view_.field[f] = fields_[f];
      dim_ += static_cast<int>(spec.obs[f].size());
    }
  }
  // The view points into the field buffers: moving keeps them, copying would not.
  ArenaObservation(ArenaObservation&&) = default;
  ArenaObservation(const ArenaObservation&) = delete;
  ArenaObservation& operator=(const ArenaObservation&) = delete;

  /// Flat numbers per agent.
  int dim() const { return dim_; }
  /// Writes `env`'s observation: agent 0's flat row to `trainee`, agent 1's to `trainer`
  /// (dim() floats each).
  void Write(const env::Env& env, float* trainee, float* trainer) {
    env.WriteObservation(view_);
    int off = 0;
    for (size_t f = 0; f < fields_.size(); ++f) {
      const int64_t s = spec_->obs[f].size();
      std::copy_n(&fields_[f][0], s, trainee + off);
      std::copy_n(&fields_[f][s], s, trainer + off);
      off += static_cast<int>(s);
    }
  }

 private:
  const env::EnvSpec* spec_;
  std::vector<std::vector<float>> fields_;
  env::ObsView view_;
  int dim_ = 0;
};

}  // namespace counterswarm::rl::league
