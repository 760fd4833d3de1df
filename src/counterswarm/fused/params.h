// The parameters of a fused network: one contiguous float buffer, cut into named slots that
// carry the names and shapes of the libtorch module they mirror (so checkpoints convert
// name by name, nn/fused_bridge.h), and the dense layers that read them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "counterswarm/fused/kernels.h"

namespace counterswarm::fused {

/// One tensor of the network.
struct ParamSlot {
  std::string name;            // libtorch name, e.g. "actor_embedding.h.0.weight"
  std::vector<int64_t> shape;  // libtorch shape
  size_t offset = 0;           // first float in the buffer (64-byte aligned)
  size_t size = 0;             // number of floats
  // Stored transposed: a Linear weight is (out × in) in libtorch and Wt (in × out) here.
  bool transposed = false;
};

class ParamTable {
 public:
  /// Adds a slot; returns its offset.
  size_t Add(std::string name, std::vector<int64_t> shape, bool transposed);
  const std::vector<ParamSlot>& slots() const { return slots_; }
  /// Floats in the buffer (slots plus alignment padding, which stays 0).
  size_t size() const { return size_; }
  /// Throws Error when no slot has that name.
  const ParamSlot& Get(const std::string& name) const;

 private:
  std::vector<ParamSlot> slots_;
  size_t size_ = 0;
};

/// A dense layer y = act(x·Wᵀ + b) reading Wt (in × out) and b at its offsets; `w` is the
/// offset of W (out × in) in the layer-copy buffer that the input gradient reads.
struct Dense {
  int in = 0, out = 0;
  size_t wt = 0, b = 0, w = 0;
  Act act = Act::kNone;
};

/// The parameter buffer and the untransposed weight copies a backward pass reads.
struct Weights {
  const float* params = nullptr;
  const float* copies = nullptr;
};

}  // namespace counterswarm::fused
