// The fused kernels against a double-precision reference in every instruction-set variant
// this CPU runs (baseline x86-64, AVX2+FMA, AVX-512): dense layers and their gradients at
// every panel/tail width, tanh and exp over their whole range.
#include "counterswarm/fused/kernels.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "support/random_floats.h"


namespace counterswarm::fused {
namespace {

std::vector<Isa> SupportedIsas() {
  std::vector<Isa> out = {Isa::kBaseline};
  if (BestIsa() != Isa::kBaseline) out.push_back(Isa::kAvx2);
  if (BestIsa() == Isa::kAvx512) out.push_back(Isa::kAvx512);
  return out;
}

// Restores the start-up variant after a test that switches it.
struct IsaGuard {
  Isa saved = ActiveIsa();
  ~IsaGuard() { SetIsa(saved); }
};

double Reference(Act act, double z) {
  if (act == Act::kTanh) return std::tanh(z);
  if (act == Act::kRelu) return z > 0 ? z : 0;
  return z;
}

TEST(FusedKernels, DenseLayerAndGradientsMatchADoubleReferenceInEveryVariant) {
  IsaGuard guard;
  for (Isa isa : SupportedIsas()) {
    SetIsa(isa);
    for (int in : {1, 3, 34, 64}) {
      for (int out : {1, 2, 16, 20, 64, 70}) {
        for (Act act : {Act::kNone, Act::kTanh, Act::kRelu}) {
          const int64_t n = 13, ldx = in + 3;
          const auto x = testing::RandomFloats(n * ldx, 1 + in, 0.7f);
          const auto wt = testing::RandomFloats(in * out, 2 + out, 0.5f);
          const auto b = testing::RandomFloats(out, 3);
          std::vector<float> y(n * out);
          LinearForward(x.data(), ldx, n, in, wt.data(), b.data(), out, act, y.data(), out);
          for (int64_t i = 0; i < n; ++i) {
            for (int j = 0; j < out; ++j) {
              double z = b[j];
              for (int k = 0; k < in; ++k) z += double{x[i * ldx + k]} * wt[k * out + j];
              ASSERT_NEAR(y[i * out + j], Reference(act, z), 2e-5 * (1 + std::fabs(z)))
                  << IsaName(isa) << " in " << in << " out " << out << " row " << i;
            }
          }
          // dx = dz·W (W = Wtᵀ) and dWt += xᵀdz, db += Σ dz.
          const auto dz = testing::RandomFloats(n * out, 4);
          std::vector<float> w(out * in);
          for (int k = 0; k < in; ++k)
            for (int j = 0; j < out; ++j) w[j * in + k] = wt[k * out + j];
          std::vector<float> dx(n * in, 1.f), dwt(in * out, 0.5f), db(out, 0.25f);
          LinearInputGrad(dz.data(), out, n, out, w.data(), in, dx.data(), in, true);
          LinearParamGrad(x.data(), ldx, dz.data(), out, n, in, out, dwt.data(), db.data());
          for (int64_t i = 0; i < n; ++i) {
            for (int k = 0; k < in; ++k) {
              double s = 1.0;
              for (int j = 0; j < out; ++j) s += double{dz[i * out + j]} * w[j * in + k];
              ASSERT_NEAR(dx[i * in + k], s, 2e-5 * (1 + std::fabs(s))) << IsaName(isa);
            }
          }
          for (int k = 0; k < in; ++k) {
            for (int j = 0; j < out; ++j) {
              double s = 0.5;
              for (int64_t i = 0; i < n; ++i) s += double{x[i * ldx + k]} * dz[i * out + j];
              ASSERT_NEAR(dwt[k * out + j], s, 2e-5 * (1 + std::fabs(s))) << IsaName(isa);
            }
          }
          for (int j = 0; j < out; ++j) {
            double s = 0.25;
            for (int64_t i = 0; i < n; ++i) s += dz[i * out + j];
            ASSERT_NEAR(db[j], s, 2e-5 * (1 + std::fabs(s))) << IsaName(isa);
          }
        }
      }
    }
  }
}

TEST(FusedKernels, TanhAndExpAreAccurateEverywhere) {
  IsaGuard guard;
  std::vector<float> xs;
  for (float x = -100.f; x <= 100.f; x += 0.0137f) xs.push_back(x);
  for (float x : {0.f, -0.f, 1e-6f, -3e-4f, 5e-4f, 7.9f, -7.91f, 88.f, -87.5f, -1e30f, 1e30f})
    xs.push_back(x);
  for (Isa isa : SupportedIsas()) {
    SetIsa(isa);
    auto t = xs, e = xs;
    TanhInPlace(t.data(), static_cast<int64_t>(t.size()));
    for (auto& x : e) x = std::min(x, 80.f);
    auto e_in = e;
    ExpInPlace(e.data(), static_cast<int64_t>(e.size()));
    for (size_t i = 0; i < xs.size(); ++i) {
      ASSERT_NEAR(t[i], std::tanh(double{xs[i]}), 3e-7) << IsaName(isa) << " tanh " << xs[i];
      const double ref = std::exp(double{e_in[i]});
      if (e_in[i] >= -87.f) {
        ASSERT_NEAR(e[i], ref, 4e-7 * ref) << IsaName(isa) << " exp " << e_in[i];
      } else {
        ASSERT_LT(e[i], 1e-37f) << IsaName(isa) << " exp " << e_in[i];
      }
    }
  }
}

TEST(FusedKernels, EverySupportedVariantCanBeSelected) {
  IsaGuard guard;
  for (Isa isa : SupportedIsas()) {
    SetIsa(isa);
    EXPECT_EQ(ActiveIsa(), isa);
  }
  EXPECT_EQ(IsaName(Isa::kAvx512), "avx512");
  EXPECT_EQ(IsaName(Isa::kAvx2), "avx2");
  EXPECT_EQ(IsaName(Isa::kBaseline), "baseline");
}

}  // namespace
}  // namespace counterswarm::fused
