#include "counterswarm/comms/spatial_hash.h"

#include <algorithm>
#include <limits>

namespace counterswarm::comms {

void SpatialHash::Build(std::span<const Vec2> p, double cell_m, LinkScratch* s) {
  const int n = static_cast<int>(p.size());
  double x_lo = std::numeric_limits<double>::infinity(), y_lo = x_lo;
  double x_hi = -x_lo, y_hi = -x_lo;
  for (const auto& q : p) {
    x_lo = std::min(x_lo, q.x());
    x_hi = std::max(x_hi, q.x());
    y_lo = std::min(y_lo, q.y());
    y_hi = std::max(y_hi, q.y());
  }
  if (n == 0) x_lo = x_hi = y_lo = y_hi = 0;
  x0_ = x_lo;
  y0_ = y_lo;
  cell_ = cell_m;
  // Enlarge cells until the grid has O(N) cells (a sparse swarm over a huge box).
  const double max_cells = 4.0 * n + 16.0;
  while (true) {
    const double fx = std::floor((x_hi - x_lo) / cell_) + 1.0;
    const double fy = std::floor((y_hi - y_lo) / cell_) + 1.0;
    if (fx * fy <= max_cells) {
      nx_ = static_cast<int>(fx);
      ny_ = static_cast<int>(fy);
      break;
    }
    cell_ *= 2.0;
  }
  const int cells = nx_ * ny_;
  // Counting sort of agents by cell; cell_start has one extra entry so that a row's run of
  // cells [x_lo, x_hi] is the contiguous range [start[row+x_lo], start[row+x_hi+1]).
  s->hash_cell_start.assign(cells + 1, 0);
  s->hash_cell_of.resize(n);
  for (int i = 0; i < n; ++i) {
    const int c = CellY(p[i].y()) * nx_ + CellX(p[i].x());
    s->hash_cell_of[i] = c;
    ++s->hash_cell_start[c + 1];
  }
  for (int c = 0; c < cells; ++c) s->hash_cell_start[c + 1] += s->hash_cell_start[c];
  s->hash_order.resize(n);
  // Stable placement: walk agents in index order and place each at its cell's next slot.
  // hash_cell_start[c] is advanced, then restored by shifting back one cell.
  for (int i = 0; i < n; ++i) s->hash_order[s->hash_cell_start[s->hash_cell_of[i]]++] = i;
  for (int c = cells; c > 0; --c) s->hash_cell_start[c] = s->hash_cell_start[c - 1];
  s->hash_cell_start[0] = 0;
}

}  // namespace counterswarm::comms
