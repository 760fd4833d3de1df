#include "counterswarm/common/uniform_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "counterswarm/common/check.h"

namespace counterswarm {

template <class T>
void UniformGrid2<T>::Reserve(int capacity, T cell) {
  CS_DEMAND(capacity >= 0 && cell > T(0), "UniformGrid2::Reserve: bad capacity or cell");
  cell_ = cell;
  inv_ = T(1) / cell;
  max_cells_ = std::max<int64_t>(64, 4 * static_cast<int64_t>(capacity));
  const auto grow = [](auto& v, size_t n) {
    if (v.size() < n) v.resize(n);
  };
  grow(start_, static_cast<size_t>(max_cells_) + 1);
  grow(items_, capacity);
  grow(px_, capacity);
  grow(py_, capacity);
  grow(cell_of_, capacity);
  num_points_ = 0;
  nx_ = ny_ = 0;
}

template <class T>
void UniformGrid2<T>::SetCell(T cell) {
  CS_DEMAND(cell > T(0), "UniformGrid2::SetCell: cell must be > 0");
  cell_ = cell;
}

template <class T>
void UniformGrid2<T>::Build(const T* x, const T* y, const uint8_t* include, int n, int stride) {
  CS_DEMAND(n <= static_cast<int>(items_.size()), "UniformGrid2::Build: more points than reserved");
  const auto X = [&](int i) { return x[static_cast<int64_t>(i) * stride]; };
  const auto Y = [&](int i) { return y[static_cast<int64_t>(i) * stride]; };
  // Bounding box of the included points.
  constexpr T kInf = std::numeric_limits<T>::infinity();
  T lx = kInf, ly = kInf, hx = -kInf, hy = -kInf;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    if (include && !include[i]) continue;
    lx = std::min(lx, X(i));
    hx = std::max(hx, X(i));
    ly = std::min(ly, Y(i));
    hy = std::max(hy, Y(i));
    ++count;
  }
  num_points_ = count;
  extent_ = count ? std::max(hx - lx, hy - ly) : T(0);
  if (count == 0) {
    nx_ = ny_ = 0;
    return;
  }
  // NaN coordinates drop out of the box (min/max ignore them) and bin into cell 0, where
  // the caller's distance test rejects them; an infinite box has no grid.
  CS_DEMAND(std::isfinite(hx - lx) && std::isfinite(hy - ly),
            "UniformGrid2::Build: infinite coordinates");
  // Grid dimensions; enlarge the cells when the box would need too many.
  double c = cell_;
  for (;;) {
    nx_ = static_cast<int64_t>((static_cast<double>(hx) - lx) / c) + 1;
    ny_ = static_cast<int64_t>((static_cast<double>(hy) - ly) / c) + 1;
    if (nx_ * ny_ <= max_cells_) break;
    c *= 1.01 * std::sqrt(static_cast<double>(nx_) * static_cast<double>(ny_) /
                          static_cast<double>(max_cells_));
  }
  inv_ = static_cast<T>(1.0 / c);
  x0_ = lx;
  y0_ = ly;
  const int64_t cells = nx_ * ny_;
  std::fill(start_.begin(), start_.begin() + cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    if (include && !include[i]) continue;
    const int64_t cx = std::min<int64_t>(Floor((X(i) - x0_) * inv_), nx_ - 1);
    const int64_t cy = std::min<int64_t>(Floor((Y(i) - y0_) * inv_), ny_ - 1);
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
    px_[k] = X(i);
    py_[k] = Y(i);
  }
  for (int64_t k = cells; k > 0; --k) start_[k] = start_[k - 1];
  start_[0] = 0;
}

template class UniformGrid2<float>;
template class UniformGrid2<double>;

}  // namespace counterswarm
