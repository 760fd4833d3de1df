// Optimal assignment (the Hungarian / Kuhn–Munkres algorithm) in O(n³).
//
// The shortest-augmenting-path formulation with row/column potentials (Jonker–Volgenant
// style, as in e-maxx's "Hungarian algorithm" write-up): rows are added one at a time and
// a Dijkstra-like sweep over columns with reduced costs finds the cheapest augmenting path.
// Rectangular problems with rows <= cols are solved directly; rows > cols are solved on the
// transpose.
#pragma once

#include <vector>

namespace counterswarm::baselines {

/// Minimum-cost assignment for a rows × cols cost matrix (row-major). Returns, for each row,
/// its column, or −1 when rows > cols and the row stays unassigned. Every column is used at
/// most once; min(rows, cols) pairs are made. Costs must be finite. Throws Error on a size
/// mismatch or a non-finite cost.
std::vector<int> SolveAssignment(const std::vector<double>& cost, int rows, int cols);

/// Reusable-workspace form (no allocation once warmed up): writes `row_to_col` (rows).
class AssignmentSolver {
 public:
  void Solve(const double* cost, int rows, int cols, int* row_to_col);

 private:
  std::vector<double> u_, v_, minv_, transposed_;
  std::vector<int> p_, way_, tmp_;
  std::vector<char> used_;
};

}  // namespace counterswarm::baselines
