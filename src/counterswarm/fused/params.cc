#include "counterswarm/fused/params.h"

#include "counterswarm/common/check.h"

namespace counterswarm::fused {

size_t ParamTable::Add(std::string name, std::vector<int64_t> shape, bool transposed) {
  ParamSlot s;
  s.name = std::move(name);
  s.size = 1;
  for (int64_t d : shape) s.size *= static_cast<size_t>(d);
  s.shape = std::move(shape);
  s.transposed = transposed;
  s.offset = (size_ + 15) / 16 * 16;
  size_ = s.offset + s.size;
  slots_.push_back(std::move(s));
  return slots_.back().offset;
}

const ParamSlot& ParamTable::Get(const std::string& name) const {
  for (const auto& s : slots_) {
    if (s.name == name) return s;
  }
  throw Error(fmt::format("fused network: no parameter named '{}'", name));
}

}  // namespace counterswarm::fused
