// k-nearest selection over candidate keys, shared by the perimeter arena's sensing and the
// radios' k-nearest and bandwidth caps.
//
// A key orders candidates nearest first with ties broken by index: either a packed
// NearKey (squared distance's float bits above the index; non-negative floats order like
// their bit patterns) or any type whose operator< does the same, e.g.
// std::pair<double, int32_t>(squared distance, index). Keys are unique (the index is part
// of them), so the selected set and its order do not depend on the algorithm.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>

namespace counterswarm {

/// Packs a non-negative squared distance and an index into one ordered key.
inline uint64_t NearKey(float d2, int index) {
  return (static_cast<uint64_t>(std::bit_cast<uint32_t>(d2)) << 32) | static_cast<uint32_t>(index);
}
/// The index of a NearKey.
inline int NearIndex(uint64_t key) { return static_cast<int>(key & 0xffffffffu); }
/// The squared distance bits of a NearKey; compare with std::bit_cast<uint32_t>(r * r).
inline uint32_t NearDistanceBits(uint64_t key) { return static_cast<uint32_t>(key >> 32); }

/// Puts the min(count, k) smallest keys first, in increasing order, and returns how many
/// that is. Sets are small (a sensing disc holds ~10-30 agents), so insertion sort is used
/// below 33 keys, where it beats std::sort.
template <class Key>
int SelectNearest(Key* keys, int count, int k) {
  if (count > k) {
    std::nth_element(keys, keys + k, keys + count);
    count = k;
  }
  if (count <= 32) {
    for (int a = 1; a < count; ++a) {
      const Key key = keys[a];
      int b = a - 1;
      while (b >= 0 && key < keys[b]) {
        keys[b + 1] = keys[b];
        --b;
      }
      keys[b + 1] = key;
    }
  } else {
    std::sort(keys, keys + count);
  }
  return count;
}

}  // namespace counterswarm
