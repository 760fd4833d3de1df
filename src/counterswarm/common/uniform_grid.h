// A uniform grid over 2-D points for O(N) neighbourhood queries, shared by the radio links
// (comms), the perimeter arena's sensing and interactions, and the world's drone-drone
// overlap check.
//
// Build() takes the bounding box of the points, lays a row-major grid of square cells over
// it and counting-sorts the points into cell order (within a cell by increasing index),
// storing index and coordinates contiguously. A query of radius r then visits, per grid
// row, ONE contiguous range of points (the cells [cx0, cx1] of a row are adjacent in
// memory): 3 ranges at r = cell, no hashing, no duplicates, a deterministic order. When the
// points are so spread out that the grid would need more than 4 cells per point of
// capacity, the cell side is enlarged until it fits (queries stay exact: the caller filters
// candidates by distance; only the candidate count grows). Build is O(N + cells), a query
// O(candidates). No allocation once the capacity has been reserved.
#pragma once

#include <cstdint>
#include <vector>

namespace counterswarm {

/// T is float (the perimeter arena) or double (radios, the world).
template <class T>
class UniformGrid2 {
 public:
  /// Prepares for up to `capacity` points with cells of side `cell` m (> 0). Keeps the
  /// storage when it is already large enough, so calling it every round does not allocate.
  void Reserve(int capacity, T cell);
  /// The requested cell side, m.
  T cell() const { return cell_; }
  /// The cell side of the last Build (>= cell()), m.
  T built_cell() const { return T(1) / inv_; }
  /// Changes the requested cell side for the next Build, m (> 0).
  void SetCell(T cell);
  /// Points binned by the last Build, and the larger side of their bounding box, m.
  int size() const { return num_points_; }
  T extent() const { return extent_; }
  /// Grid dimensions of the last Build (cells along x and y).
  int64_t nx() const { return nx_; }
  int64_t ny() const { return ny_; }

  /// Bins the points (x[i * stride], y[i * stride]) for i in [0, n) with include[i] != 0
  /// (include may be null: every point). Coordinates of included points must be finite;
  /// n must not exceed the reserved capacity.
  void Build(const T* x, const T* y, const uint8_t* include, int n, int stride = 1);

  /// Calls fn(index, x, y) for every binned point in a cell that overlaps the square of
  /// half-width `radius` around (qx, qy): a superset of the points within `radius` (the
  /// caller filters by distance). Each point at most once; order: rows bottom-up, then
  /// cells left to right, then increasing index.
  template <class Fn>
  void ForEachCandidate(T qx, T qy, T radius, Fn&& fn) const {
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
  static int64_t Floor(T s) {
    if (!(s > T(-1e15))) return -(int64_t{1} << 50);  // also catches NaN
    if (!(s < T(1e15))) return int64_t{1} << 50;
    const int64_t i = static_cast<int64_t>(s);
    return i - (s < static_cast<T>(i));
  }

  T cell_ = 1;
  T inv_ = 1;              // 1 / built cell side
  T x0_ = 0, y0_ = 0;      // grid origin (bounding-box minimum), m
  int64_t nx_ = 0, ny_ = 0;
  int64_t max_cells_ = 0;
  int num_points_ = 0;
  T extent_ = 0;
  std::vector<int> start_;    // (cells + 1) prefix sums in row-major cell order
  std::vector<int> items_;    // point indices in cell order
  std::vector<T> px_, py_;    // coordinates in cell order
  std::vector<int> cell_of_;  // per input point: its cell
};

extern template class UniformGrid2<float>;
extern template class UniformGrid2<double>;

}  // namespace counterswarm
