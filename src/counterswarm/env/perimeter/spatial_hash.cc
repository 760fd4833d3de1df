#include "counterswarm/env/perimeter/spatial_hash.h"

#include <algorithm>
#include <cmath>

#include "counterswarm/common/check.h"

namespace counterswarm::env::perimeter {

void SpatialHash::Reserve(int capacity, float cell) {
  CS_DEMAND(capacity >= 0 && cell > 0.f, "SpatialHash::Reserve: bad capacity or cell");
  cell_ = cell;
  inv_ = 1.f / cell;
  max_cells_ = std::max<int64_t>(64, 4 * static_cast<int64_t>(capacity));
  start_.assign(max_cells_ + 1, 0);
  items_.assign(capacity, 0);
  px_.assign(capacity, 0.f);
  py_.assign(capacity, 0.f);
  cell_of_.assign(capacity, 0);
  num_points_ = 0;
  nx_ = ny_ = 0;
}

void SpatialHash::Build(const float* x, const float* y, const uint8_t* include, int n) {
  CS_DEMAND(n <= static_cast<int>(items_.size()), "SpatialHash::Build: more points than reserved");
  // Bounding box of the included points.
  float lx = INFINITY, ly = INFINITY, hx = -INFINITY, hy = -INFINITY;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    if (include && !include[i]) continue;
    lx = std::min(lx, x[i]);
    hx = std::max(hx, x[i]);
    ly = std::min(ly, y[i]);
    hy = std::max(hy, y[i]);
    ++count;
  }
  num_points_ = count;
  extent_ = count ? std::max(hx - lx, hy - ly) : 0.f;
  if (count == 0) {
    nx_ = ny_ = 0;
    return;
  }
  // Grid dimensions; enlarge the cells when the box would need too many.
  double c = cell_;
  for (;;) {
    nx_ = static_cast<int64_t>((static_cast<double>(hx) - lx) / c) + 1;
    ny_ = static_cast<int64_t>((static_cast<double>(hy) - ly) / c) + 1;
    if (nx_ * ny_ <= max_cells_) break;
    c *= 1.01 * std::sqrt(static_cast<double>(nx_) * static_cast<double>(ny_) /
                          static_cast<double>(max_cells_));
  }
  inv_ = static_cast<float>(1.0 / c);
  x0_ = lx;
  y0_ = ly;
  const int64_t cells = nx_ * ny_;
  std::fill(start_.begin(), start_.begin() + cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    if (include && !include[i]) continue;
    const int64_t cx = std::min<int64_t>(Floor((x[i] - x0_) * inv_), nx_ - 1);
    const int64_t cy = std::min<int64_t>(Floor((y[i] - y0_) * inv_), ny_ - 1);
    const int cell = static_cast<int>(std::max<int64_t>(cy, 0) * nx_ + std::max<int64_t>(cx, 0));
    cell_of_[i] = cell;
    ++start_[cell + 1];
  }
  for (int64_t k = 1; k <= cells; ++k) start_[k] += start_[k - 1];
  // Stable scatter with start_[cell] as the cursor; afterwards start_[cell] is the end of
  // that cell, so shift back by one.
  for (int i = 0; i < n; ++i) {
    if (include && !include[i]) continue;
    const int k = start_[cell_of_[i]]++;
    items_[k] = i;
    px_[k] = x[i];
    py_[k] = y[i];
  }
  for (int64_t k = cells; k > 0; --k) start_[k] = start_[k - 1];
  start_[0] = 0;
}

}  // namespace counterswarm::env::perimeter
