// What every env declares about itself (EnvPool's spec, Drake's @system block): the
// observation fields each agent receives, the action it takes, how many agents an env has
// and which team each is on. Trainers size their networks from it, the batched env lays out
// its buffers by it, `counterswarm env describe` prints it as the env card, and the Python
// bindings read it instead of re-typing it.
//
// Observation layout. One agent's observation is a list of named fields, each a float32
// array of a fixed per-agent shape:
//   vector  shape {n}          a flat feature vector (own state, goal, ...)
//   set     shape {slots, dim} a padded set of `slots` entries of `dim` features; `mask`
//                              names its mask field (1 = entry present, 0 = padding)
//   mask    shape {slots}      the 0/1 mask of a set
// A batch of E envs with A agents stores field f as one contiguous (E × A × size(f)) array,
// env-major then agent-major (batch_buffers.h).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace counterswarm::env {

enum class FieldKind { kVector, kSet, kMask };

/// "vector", "set", "mask".
const char* FieldKindName(FieldKind kind);

/// One named observation field (see the header comment).
struct ObsField {
  std::string name;
  FieldKind kind = FieldKind::kVector;
  std::vector<int> shape;  // per agent: {n} (vector, mask) or {slots, dim} (set)
  // Bounds per feature (feature_dim() entries: the last dimension of a vector or set, one
  // for a mask; every slot obeys them); ±inf where a feature is unbounded. Empty = unbounded.
  std::vector<float> low, high;
  std::string unit;         // e.g. "m / scale_m", "1" (dimensionless)
  std::string description;  // what the entries mean
  std::string mask;         // set only: name of its mask field
  std::string role;         // set only: "teammates" or "opponents" (what embeddings pair up)

  /// Numbers per agent (product of shape).
  int64_t size() const;
  /// Features per entry: the last dimension of a vector or set; 1 for a mask (each slot is
  /// one 0/1 entry).
  int feature_dim() const {
    if (kind == FieldKind::kMask) return 1;
    return shape.empty() ? 0 : shape.back();
  }
  /// Set slots (sets and masks: shape[0]; vectors: 1).
  int slots() const { return kind == FieldKind::kSet || kind == FieldKind::kMask ? shape[0] : 1; }
};

/// The action every agent takes each tick: float32 × dim.
struct ActionSpec {
  int dim = 0;
  std::vector<float> low, high;  // per component; what the env accepts without clipping
  std::string unit;
  std::string description;
};

/// Everything a trainer, the batched env and the docs need to know about an env.
struct EnvSpec {
  std::string name;         // registry name ("perimeter", "flight")
  std::string description;  // one paragraph
  int agents_per_env = 1;   // agents that observe and act in one env (all learn)
  std::vector<std::string> teams;  // team names; learners are team 0
  std::vector<int> team_of;        // (agents_per_env) team index of each agent
  std::vector<ObsField> obs;
  ActionSpec action;
  double dt_s = 0;   // s per tick
  int max_ticks = 0;  // time limit (truncation)
  std::string rewards;       // the reward rules, in words (card)
  std::string terminations;  // terminated / truncated rules, in words (card)
  // Names of the extra per-episode statistics (EpisodeStats::extra), e.g. "interdictions".
  std::vector<std::string> episode_stats;

  /// Index of the field named `name`; throws Error naming the known fields.
  int FieldIndex(std::string_view name) const;
  /// Index of the field named `name`, or -1.
  int FindField(std::string_view name) const;
  /// Sum of the per-agent sizes of every field.
  int64_t obs_numbers() const;
  /// Throws Error when the spec is inconsistent (shapes, masks, bounds, teams).
  void Validate() const;
  /// True when shapes, kinds and action are the same (names, texts and bounds may differ).
  bool SameLayout(const EnvSpec& other) const;
  /// The env card: a plain-text table of every field, the action, rewards, terminations.
  std::string Card() const;
};

}  // namespace counterswarm::env
