// A uniform grid over 2D points for O(N) neighbourhood queries (the arena's spatial hash).
//
// Build() takes the bounding box of the points, lays a row-major grid of square cells of
// side `cell` over it, and counting-sorts the points into cell order (within a cell by
// increasing index), storing index and coordinates contiguously. A query of radius r then
// visits, per grid row, ONE contiguous range of points (the cells [cx0, cx1] of that row are
// adjacent in memory): 3 ranges at r = cell, no hashing, no duplicates, deterministic order.
// When the points are so spread out that the grid would need more than 4 cells per point
// of capacity, the cell side is enlarged until it fits (queries stay exact: the caller
// filters candidates by distance; only the candidate count grows). Build is O(N + cells),
// a query O(candidates). No allocation after Reserve().
#pragma once

#include <cstdint>
#include <vector>

namespace counterswarm::env::perimeter {

class SpatialHash {
 public:
  /// Prepares for up to `capacity` points with cells of side `cell` m (> 0).
  void Reserve(int capacity, float cell);
  /// The requested cell side, m.
  float cell() const { return cell_; }
  /// The cell side of the last Build (>= cell()), m.
  float built_cell() const { return 1.f / inv_; }
  /// Changes the requested cell side for the next Build, m (> 0).
  void SetCell(float cell) { cell_ = cell; }
  /// Points binned by the last Build, and the larger side of their bounding box, m.
  int size() const { return num_points_; }
  float extent() const { return extent_; }

  /// Bins points (x[i], y[i]) for i in [0, n) with include[i] != 0 (include may be null).
  /// Coordinates must be finite.
  void Build(const float* x, const float* y, const uint8_t* include, int n);

  /// Calls fn(index, x, y) for every binned point in a cell that overlaps the square of
  /// half-width `radius` around (qx, qy) (a superset of the points within `radius`; the
  /// caller filters by distance). Each point at most once; order: rows bottom-up, then
  /// cells left to right, then increasing index.
  template <class Fn>
  void ForEachCandidate(float qx, float qy, float radius, Fn&& fn) const {
    if (num_points_ == 0) return;
    int64_t cx0 = Floor((qx - radius - x0_) * inv_), cx1 = Floor((qx + radius - x0_) * inv_);
    int64_t cy0 = Floor((qy - radius - y0_) * inv_), cy1 = Floor((qy + radius - y0_) * inv_);
    if (cx1 < 0 || cy1 < 0 || cx0 >= nx_ || cy0 >= ny_) return;
    cx0 = cx0 < 0 ? 0 : cx0;
    cy0 = cy0 < 0 ? 0 : cy0;
    cx1 = cx1 >= nx_ ? nx_ - 1 : cx1;
    cy1 = cy1 >= ny_ ? ny_ - 1 : cy1;
    for (int64_t cy = cy0; cy <= cy1; ++cy) {
      const int64_t row = cy * nx_;
      const int end = start_[row + cx1 + 1];
      for (int k = start_[row + cx0]; k < end; ++k) fn(items_[k], px_[k], py_[k]);
    }
  }

 private:
  // floor() without a libm call (the default x86-64 target has no SSE4.1 roundss).
  static int64_t Floor(float s) {
    if (!(s > -1e15f)) return -(int64_t{1} << 50);  // also catches NaN
    if (!(s < 1e15f)) return int64_t{1} << 50;
    const int64_t i = static_cast<int64_t>(s);
    return i - (s < static_cast<float>(i));
  }

  float cell_ = 1.f;
  float inv_ = 1.f;          // 1 / built cell side
  float x0_ = 0.f, y0_ = 0.f;  // grid origin (bounding-box minimum), m
  int64_t nx_ = 0, ny_ = 0;
  int64_t max_cells_ = 0;
  int num_points_ = 0;
  float extent_ = 0.f;
  std::vector<int> start_;           // (cells + 1) prefix sums in row-major cell order
  std::vector<int> items_;           // point indices in cell order
  std::vector<float> px_, py_;       // coordinates in cell order
  std::vector<int> cell_of_;         // per input point: its cell
};

}  // namespace counterswarm::env::perimeter
