// A bump allocator for one thread's per-chunk scratch (activations, gradients, element
// lists). Take() hands out uninitialised, 64-byte aligned spans; Reset() starts over. When a
// chunk needs more than the block holds, the extra comes from side blocks and the next
// Reset() grows the block to the high-water mark, so after one worst-case warm-up chunk
// nothing is allocated again.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

namespace counterswarm::fused {

template <class T>
class Arena {
 public:
  static constexpr size_t kAlign = 64 / sizeof(T);

  T* Take(size_t n) {
    n = (n + kAlign - 1) / kAlign * kAlign;
    if (used_ + n <= capacity_) {
      T* p = Base() + used_;
      used_ += n;
      return p;
    }
    extra_ += n;
    side_.emplace_back(n + kAlign);
    return Aligned(side_.back().data());
  }
  void Reset() {
    if (!side_.empty()) {
      capacity_ = used_ + extra_;
      block_.assign(capacity_ + kAlign, T{});
      side_.clear();
    }
    used_ = 0;
    extra_ = 0;
  }
  size_t capacity() const { return capacity_; }

 private:
  static T* Aligned(T* p) {
    const auto a = reinterpret_cast<uintptr_t>(p);
    return reinterpret_cast<T*>((a + 63) / 64 * 64);
  }
  T* Base() { return Aligned(block_.data()); }

  std::vector<T> block_;
  std::deque<std::vector<T>> side_;
  size_t capacity_ = 0, used_ = 0, extra_ = 0;
};

}  // namespace counterswarm::fused
