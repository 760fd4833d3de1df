#include "counterswarm/baselines/assignment.h"

#include <cmath>
#include <limits>

#include "counterswarm/common/check.h"

namespace counterswarm::baselines {

std::vector<int> SolveAssignment(const std::vector<double>& cost, int rows, int cols) {
  ThrowUnless(rows >= 0 && cols >= 0, "SolveAssignment: negative size {} × {}", rows, cols);
  ThrowUnless(cost.size() == static_cast<size_t>(rows) * static_cast<size_t>(cols),
              "SolveAssignment: cost has {} entries, expected rows × cols = {} × {}", cost.size(),
              rows, cols);
  for (double c : cost) {
    ThrowUnless(std::isfinite(c), "SolveAssignment: costs must be finite, got {}", c);
  }
  std::vector<int> out(rows, -1);
  AssignmentSolver solver;
  solver.Solve(cost.data(), rows, cols, out.data());
  return out;
}

void AssignmentSolver::Solve(const double* cost, int rows, int cols, int* row_to_col) {
  for (int i = 0; i < rows; ++i) row_to_col[i] = -1;
  if (rows == 0 || cols == 0) return;
  if (rows > cols) {
    // Solve the transpose (cols rows ≤ rows columns), then invert the matching.
    transposed_.resize(static_cast<size_t>(rows) * cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) transposed_[static_cast<size_t>(j) * rows + i] = cost[static_cast<size_t>(i) * cols + j];
    tmp_.resize(cols);
    // The rows <= cols branch touches neither transposed_ nor tmp_.
    Solve(transposed_.data(), cols, rows, tmp_.data());
    for (int j = 0; j < cols; ++j)
      if (tmp_[j] >= 0) row_to_col[tmp_[j]] = j;
    return;
  }
  // rows <= cols. 1-based arrays as in the classic formulation: p[j] = row matched to column
  // j (0 = none), u/v potentials, way[j] = previous column on the augmenting path.
  const int n = rows, m = cols;
  const double kInf = std::numeric_limits<double>::infinity();
  u_.assign(n + 1, 0.0);
  v_.assign(m + 1, 0.0);
  p_.assign(m + 1, 0);
  way_.assign(m + 1, 0);
  minv_.resize(m + 1);
  used_.resize(m + 1);
  auto a = [&](int i, int j) { return cost[static_cast<size_t>(i - 1) * m + (j - 1)]; };
  for (int i = 1; i <= n; ++i) {
    p_[0] = i;
    int j0 = 0;
    std::fill(minv_.begin(), minv_.end(), kInf);
    std::fill(used_.begin(), used_.end(), 0);
    do {
      used_[j0] = 1;
      const int i0 = p_[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used_[j]) continue;
        const double cur = a(i0, j) - u_[i0] - v_[j];
        if (cur < minv_[j]) {
          minv_[j] = cur;
          way_[j] = j0;
        }
        if (minv_[j] < delta) {
          delta = minv_[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used_[j]) {
          u_[p_[j]] += delta;
          v_[j] -= delta;
        } else {
          minv_[j] -= delta;
        }
      }
      j0 = j1;
    } while (p_[j0] != 0);
    do {
      const int j1 = way_[j0];
      p_[j0] = p_[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  for (int j = 1; j <= m; ++j)
    if (p_[j] != 0) row_to_col[p_[j] - 1] = j - 1;
}

}  // namespace counterswarm::baselines
