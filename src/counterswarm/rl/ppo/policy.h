// The inference-only policy: the actor of a trained PPO model (its embedding, mean head and
// action σ; no critic, no optimizer state), acting on observations laid out by an env spec.
// What eval, replays, baseline comparisons and the bindings use; loadable from any PPO
// checkpoint (`train --env NAME` and `perimeter train` runs).
//
// Observations are written straight into the policy's buffers (Observations(spec, rows):
// one span per spec field, rows × the field's per-agent size, the layout env::BatchBuffers
// uses), then Act() fills rows × action_dim actions: the deterministic mean μ, or with
// Sample() μ + σ·ε, ε ~ N(0, 1) drawn row-major from the caller's Rng. The spec may differ
// from the trained one in set sizes (another swarm size): set embeddings take any, concat
// throws a clear Error.
//
// Backend: the model's `model.backend`. With "fused" (the default) Act runs the fused
// network (fused/, a copy of the parameters taken at construction; several times faster
// than libtorch at these sizes, equal to it within float rounding); with "torch" the
// libtorch modules, which share the model's parameters. Set sizes beyond the fused kernels'
// limits (attention: 256 opponent slots) act through libtorch under either backend.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <toml++/toml.h>
#include <torch/torch.h>

#include "counterswarm/common/rng.h"
#include "counterswarm/env/core/env_spec.h"
#include "counterswarm/fused/actor_critic.h"
#include "counterswarm/nn/actor_critic.h"
#include "counterswarm/rl/ppo/ppo.h"

namespace counterswarm::rl::ppo {

class Policy {
 public:
  /// The actor of `model` (the critic is not used).
  explicit Policy(const nn::ActorCritic& model);
  /// Loads the actor of checkpoint `path` with the env it was trained on. Throws Error
  /// naming the file on a missing, corrupt or mismatched checkpoint.
  static Policy Load(const std::filesystem::path& path);

  /// The env it was trained on (empty for a Policy made from a model): its registry name,
  /// its resolved config table and its spec.
  const std::string& env_name() const { return env_name_; }
  const toml::table& env_config() const { return env_config_; }
  const env::EnvSpec& trained_spec() const { return trained_spec_; }
  /// Kind of the actor's embedding ("concat", "mean", "attention").
  const std::string& embedding_kind() const { return kind_; }
  int action_dim() const { return action_dim_; }
  /// "fused" or "torch" (see the header).
  const std::string& backend() const { return backend_; }
  /// σ per action dimension (exp of the trained log σ).
  std::span<const float> action_std() const { return std_; }

  /// Buffers for the observations of `rows` agents of an env with `spec` (one span per
  /// spec field); reallocated only when the spec's shapes or `rows` change.
  const std::vector<std::span<float>>& Observations(const env::EnvSpec& spec, int64_t rows);
  /// The deterministic mean actions μ for the observations in the buffers
  /// (rows × action_dim values).
  void Act(std::span<float> actions);
  /// Sampled actions μ + σ·ε with ε ~ N(0, 1) from `rng`, drawn in row-major order.
  void Sample(std::span<float> actions, Rng& rng);

 private:
  nn::Embedding embedding_{nullptr};
  torch::nn::Linear mu_head_{nullptr};
  bool bound_mean_ = false;
  std::string kind_;
  int action_dim_ = 0;
  std::string backend_;
  std::shared_ptr<const fused::ActorCritic> fused_;  // backend "fused"; shared by copies
  std::vector<float> std_;
  std::string env_name_;
  toml::table env_config_;
  env::EnvSpec trained_spec_;
  // Observation buffers of the current shape. A copy of a Policy shares the parameters
  // but starts with buffers of its own.
  struct Buffers {
    std::vector<int64_t> shape_key;
    ObsLayout layout;
    ObsTensors obs;
    std::vector<std::span<float>> spans;
    fused::Context ctx;          // the fused forward's scratch
    // The fused network for these set sizes when they differ from the trained ones (a
    // fused embedding's strides are its construction sizes; the parameters are the same).
    std::shared_ptr<const fused::ActorCritic> sized;
    bool torch_only = false;  // sizes beyond the fused kernels' limits: act with libtorch
    std::vector<int64_t> iota;   // rows 0..n−1
    Buffers() = default;
    Buffers(const Buffers&) {}
    Buffers& operator=(const Buffers&) {
      *this = Buffers();
      return *this;
    }
    Buffers(Buffers&&) = default;
    Buffers& operator=(Buffers&&) = default;
  };
  Buffers buf_;
};

}  // namespace counterswarm::rl::ppo
