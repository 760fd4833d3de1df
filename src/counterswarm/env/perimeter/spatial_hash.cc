#include "counterswarm/env/perimeter/spatial_hash.h"

#include <algorithm>

#include "counterswarm/common/check.h"

namespace counterswarm::env::perimeter {

void SpatialHash::Reserve(int capacity, float cell) {
  CS_DEMAND(capacity >= 0 && cell > 0.f, "SpatialHash::Reserve: bad capacity or cell");
  cell_ = cell;
  inv_cell_ = 1.f / cell;
  uint32_t buckets = 16;
  while (buckets < 2u * static_cast<uint32_t>(capacity)) buckets <<= 1;
  mask_ = buckets - 1;
  start_.assign(buckets + 1, 0);
  items_.assign(capacity, 0);
  bucket_of_.assign(capacity, 0);
  mark_.assign(buckets, 0);
  marked_.clear();
  marked_.reserve(buckets);
}

void SpatialHash::Build(const float* x, const float* y, const uint8_t* include, int n) {
  CS_DEMAND(n <= static_cast<int>(items_.size()), "SpatialHash::Build: more points than reserved");
  std::fill(start_.begin(), start_.end(), 0);
  // Count points per bucket (shifted by one for the prefix sum).
  for (int i = 0; i < n; ++i) {
    if (include && !include[i]) continue;
    const uint32_t b = Bucket(CellOf(x[i]), CellOf(y[i]));
    bucket_of_[i] = b;
    ++start_[b + 1];
  }
  for (size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
  // Stable scatter: use start_[b] as the running cursor, then shift back.
  for (int i = 0; i < n; ++i) {
    if (include && !include[i]) continue;
    items_[start_[bucket_of_[i]]++] = i;
  }
  for (size_t b = start_.size() - 1; b > 0; --b) start_[b] = start_[b - 1];
  start_[0] = 0;
}

bool SpatialHash::MarkBucket(uint32_t b) const {
  if (mark_[b]) return false;
  mark_[b] = 1;
  marked_.push_back(b);
  return true;
}

void SpatialHash::ClearMarks() const {
  for (uint32_t b : marked_) mark_[b] = 0;
  marked_.clear();
}

}  // namespace counterswarm::env::perimeter
