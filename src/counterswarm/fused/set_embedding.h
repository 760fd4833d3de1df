// The fused twins of nn/embedding.h's concat, mean and attention embeddings: the same
// functions of the observation (same parameter names and shapes), forward and hand-derived
// backward over a chunk of samples.
//
// Mean and attention run their element networks only on the present elements (mask > 0.5),
// packed row after row: the masked-out ones contribute exactly nothing to the output or the
// gradient in the libtorch form, so skipping them changes no value, only the cost (every
// dead attacker and empty slot is free). Masks are 0/1 as the env specs declare; concat
// multiplies by the mask as libtorch does.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "counterswarm/fused/arena.h"
#include "counterswarm/fused/mlp.h"
#include "counterswarm/fused/params.h"

namespace counterswarm::fused {

/// Observation sizes (nn::SetDims).
struct Dims {
  int self_dim = 2, max_mates = 9, mate_dim = 2, max_foes = 10, foe_dim = 3;
};

/// Sample-major observation arrays: row r's own features at self + r·self_dim, its
/// teammates at mates + r·max_mates·mate_dim with the mask at mate_mask + r·max_mates, the
/// attackers likewise. Set pointers may be null when the set has no slots.
struct SetInput {
  Dims dims;
  const float* self = nullptr;
  const float* mates = nullptr;
  const float* mate_mask = nullptr;
  const float* foes = nullptr;
  const float* foe_mask = nullptr;
};

/// Architecture of one embedding (nn::EmbeddingConfig).
struct EmbeddingSpec {
  std::string kind = "attention";
  int hidden = 64, hidden_layers = 2, set_dim = 16, phi_layers = 1;
  Act act = Act::kTanh;
};

/// Scratch of one forward that its backward reads (lives in a thread's arena).
struct EmbeddingTape {
  int64_t n = 0;
  const float* out = nullptr;
  Mlp::Tape net[4];            // the sub-networks' tapes
  int32_t* seg[2] = {};        // per sample, first packed row of set 0/1 (n + 1 entries)
  float* pooled_in = nullptr;  // the H input (n × H.in)
  float* alpha = nullptr;      // attention weights, per sample nq × nf, packed
  int32_t* alpha_at = nullptr; // per sample, first weight (n + 1 entries)
  const float* q = nullptr;    // attention outputs of f_q, f_k, f_v, and e
  const float* k = nullptr;
  const float* v = nullptr;
  float* e = nullptr;
};

class SetEmbedding {
 public:
  virtual ~SetEmbedding() = default;
  virtual int output_dim() const = 0;
  virtual std::string kind() const = 0;
  /// Features (n × output_dim, contiguous, from `floats`) of rows idx[0..n) of `in`.
  virtual const float* Forward(const Weights& w, Arena<float>& floats, Arena<int32_t>& ints,
                               const SetInput& in, const int64_t* idx, int64_t n,
                               EmbeddingTape* tape) const = 0;
  /// Adds ∂L/∂params to `grad` given dout = ∂L/∂features (n × output_dim; overwritten).
  virtual void Backward(const Weights& w, Arena<float>& floats, const EmbeddingTape& tape,
                        float* dout, float* grad) const = 0;
  virtual void RefreshCopies(const float* params, float* copies) const = 0;
  /// Floating-point operations of the forward that wrote `tape` (multiply-adds count 2;
  /// only the present elements, which are all the fused pass computes).
  virtual double Flops(const EmbeddingTape& tape) const = 0;
};

/// Builds the embedding `spec.kind` for `dims`, registering its parameters under `prefix`
/// (e.g. "actor_embedding"). Throws Error for an unknown kind.
std::unique_ptr<SetEmbedding> MakeSetEmbedding(const EmbeddingSpec& spec, const Dims& dims,
                                               const std::string& prefix, ParamTable* table,
                                               size_t* copies);

}  // namespace counterswarm::fused
