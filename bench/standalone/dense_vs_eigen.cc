// Throwaway-style measurement kept for the record (docs/performance.md, "Fused networks"):
// one dense layer y = tanh(x·Wt + b) of the PPO nets' shapes, fused kernel vs Eigen 3.4's
// GEMM + array tanh, single thread. Not part of the build: Eigen's instruction set is
// fixed at compile time, so it is built here with -march=native, which the project cannot
// ship. Build and run from the repository root after `make build`:
//
//   g++ -std=c++20 -O3 -march=native -DNDEBUG -I src -I /usr/include/eigen3 \
//       bench/standalone/dense_vs_eigen.cc build/release/src/counterswarm/fused/libcs_fused.a \
//       build/release/src/counterswarm/common/libcs_common.a -lfmt -o /tmp/dense_vs_eigen
//   /tmp/dense_vs_eigen
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "counterswarm/fused/kernels.h"

namespace {

using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

template <class F>
double Seconds(F&& f, int reps) {
  f();
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
}

void Shape(int n, int in, int out) {
  std::mt19937 gen(1);
  std::normal_distribution<float> d;
  RowMat x(n, in), wt(in, out), y(n, out);
  Eigen::RowVectorXf b(out);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = d(gen);
  for (int i = 0; i < wt.size(); ++i) wt.data()[i] = 0.2f * d(gen);
  for (int i = 0; i < b.size(); ++i) b[i] = d(gen);
  const int reps = 200;
  const double fused = Seconds(
      [&] {
        counterswarm::fused::LinearForward(x.data(), in, n, in, wt.data(), b.data(), out,
                                           counterswarm::fused::Act::kTanh, y.data(), out);
      },
      reps);
  const double eigen = Seconds(
      [&] {
        y.noalias() = x * wt;
        y.rowwise() += b;
        y = y.array().tanh().matrix();
      },
      reps);
  const double flops = 2.0 * n * in * out;
  std::printf("%5d x %3d -> %3d   fused %6.1f GFLOP/s   eigen %6.1f GFLOP/s   (isa %s)\n", n,
              in, out, flops / fused / 1e9, flops / eigen / 1e9,
              counterswarm::fused::IsaName(counterswarm::fused::ActiveIsa()).c_str());
}

}  // namespace

int main() {
  // Element nets (3→16, 16→16 over ~19 elements × 256 samples), H (34→64, 64→64), heads.
  Shape(4864, 3, 16);
  Shape(4864, 16, 16);
  Shape(256, 34, 64);
  Shape(256, 64, 64);
  Shape(256, 64, 2);
  Shape(4096, 64, 64);
  // SAC's 2×256 MLPs at batch 256.
  Shape(256, 20, 256);
  Shape(256, 256, 256);
  return 0;
}
