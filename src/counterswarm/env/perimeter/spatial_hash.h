// A uniform-grid spatial hash over 2D points for O(N) neighbourhood queries.
//
// Points are binned into square cells of side `cell`; cell coordinates are hashed into a
// power-of-two table of buckets (at least 2× the point capacity), and a counting sort
// stores each bucket's point indices contiguously, in increasing index order, so queries
// are deterministic. Two cells may share a bucket; queries filter by distance, so that only
// costs time. Build is O(N + buckets), a radius query visits the 3 × 3 (or more, when the
// radius exceeds the cell) block of cells around the query point. No allocation after
// Reserve().
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace counterswarm::env::perimeter {

class SpatialHash {
 public:
  /// Prepares for up to `capacity` points with cells of side `cell` m (> 0).
  void Reserve(int capacity, float cell);
  float cell() const { return cell_; }

  /// Bins points (x[i], y[i]) for i in [0, n) with include[i] != 0 (include may be null).
  void Build(const float* x, const float* y, const uint8_t* include, int n);

  /// Calls fn(index) for every binned point whose cell lies within `radius` of (qx, qy)
  /// (a superset of the points within `radius`; the caller filters by distance). Indices of
  /// one bucket come in increasing order; buckets in cell order.
  template <class Fn>
  void ForEachCandidate(float qx, float qy, float radius, Fn&& fn) const {
    const int64_t cx0 = CellOf(qx - radius), cx1 = CellOf(qx + radius);
    const int64_t cy0 = CellOf(qy - radius), cy1 = CellOf(qy + radius);
    // Cells that share a bucket would be visited twice; a visited-bucket check keeps each
    // point reported once when the block is larger than 3 × 3.
    const bool dedupe = (cx1 - cx0 + 1) * (cy1 - cy0 + 1) > 9;
    int visited[9];
    int num_visited = 0;
    for (int64_t cy = cy0; cy <= cy1; ++cy) {
      for (int64_t cx = cx0; cx <= cx1; ++cx) {
        const uint32_t b = Bucket(cx, cy);
        if (dedupe) {
          if (!MarkBucket(b)) continue;
        } else {
          bool seen = false;
          for (int k = 0; k < num_visited; ++k) seen |= (visited[k] == static_cast<int>(b));
          if (seen) continue;
          visited[num_visited++] = static_cast<int>(b);
        }
        for (int k = start_[b]; k < start_[b + 1]; ++k) fn(items_[k]);
      }
    }
    if (dedupe) ClearMarks();
  }

 private:
  int64_t CellOf(float v) const { return static_cast<int64_t>(std::floor(v * inv_cell_)); }
  uint32_t Bucket(int64_t cx, int64_t cy) const {
    uint64_t h = static_cast<uint64_t>(cx) * 0x9E3779B97F4A7C15ull ^
                 static_cast<uint64_t>(cy) * 0xC2B2AE3D27D4EB4Full;
    h ^= h >> 29;
    return static_cast<uint32_t>(h & mask_);
  }
  bool MarkBucket(uint32_t b) const;
  void ClearMarks() const;

  float cell_ = 1.f, inv_cell_ = 1.f;
  uint32_t mask_ = 0;
  std::vector<int> start_;    // (buckets + 1) prefix sums
  std::vector<int> items_;    // point indices grouped by bucket
  std::vector<uint32_t> bucket_of_;  // per point
  mutable std::vector<uint8_t> mark_;
  mutable std::vector<uint32_t> marked_;
};

}  // namespace counterswarm::env::perimeter
