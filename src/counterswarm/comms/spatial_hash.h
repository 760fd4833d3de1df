// A uniform grid over the agents' bounding box, rebuilt each round by counting sort
// (O(N), no allocation once warm). With cell size >= r, every agent within distance r of
// a query point lies in the 3x3 block of cells around the query's cell, so a finite-range
// radio examines only nearby pairs instead of all N^2.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>

#include "counterswarm/comms/link_set.h"

namespace counterswarm::comms {

/// A view of a built grid whose storage lives in a LinkScratch.
class SpatialHash {
 public:
  /// Builds the grid over `p` with cells of at least `cell_m` (> 0). The cell is enlarged
  /// when the box would need more than 4 N + 16 cells (sparse swarms), which keeps memory
  /// O(N) and the query exact.
  void Build(std::span<const Vec2> p, double cell_m, LinkScratch* scratch);

  /// Calls fn(index) for every agent in the 3x3 cells around q (a superset of the agents
  /// within cell_m of q; callers test the distance).
  template <class F>
  void ForEachNear(const Vec2& q, const LinkScratch& s, F&& fn) const {
    const int cx = CellX(q.x()), cy = CellY(q.y());
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y) {
      const int row = y * nx_;
      const int x_lo = std::max(cx - 1, 0), x_hi = std::min(cx + 1, nx_ - 1);
      const int32_t begin = s.hash_cell_start[row + x_lo];
      const int32_t end = s.hash_cell_start[row + x_hi + 1];
      for (int32_t k = begin; k < end; ++k) fn(s.hash_order[k]);
    }
  }

  double cell_m() const { return cell_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }

 private:
  int CellX(double x) const { return Clamp(static_cast<int64_t>(std::floor((x - x0_) / cell_)), nx_); }
  int CellY(double y) const { return Clamp(static_cast<int64_t>(std::floor((y - y0_) / cell_)), ny_); }
  static int Clamp(int64_t i, int n) {
    return static_cast<int>(i < 0 ? 0 : (i >= n ? n - 1 : i));
  }
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
};

}  // namespace counterswarm::comms
