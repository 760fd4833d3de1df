#include "counterswarm/fused/kernels.h"

#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "counterswarm/common/check.h"

// The bodies (kernels_impl.inc) are written once with GCC vector extensions and compiled
// three times below, each copy for one instruction set with vectors of that set's width.
// Vectors pass only between always-inlined helpers, never across an ABI boundary, so
// -Wpsabi's note does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace counterswarm::fused {
namespace {

#define CS_INLINE [[gnu::always_inline]] inline

// ---------------------------------------------------------------- the three variants

struct Table {
  decltype(&LinearForward) forward;
  decltype(&LinearInputGrad) input_grad;
  decltype(&LinearParamGrad) param_grad;
  decltype(&ActivationBackward) act_backward;
  decltype(&AttentionForward) attention_forward;
  decltype(&AttentionBackward) attention_backward;
  decltype(&SegmentMean) segment_mean;
  decltype(&SegmentMeanGrad) segment_mean_grad;
  decltype(&TanhInPlace) tanh;
  decltype(&ExpInPlace) exp;
};

// One copy of the kernels per instruction set (kernels_impl.inc).
namespace avx512 {
#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512dq,avx512bw,avx2,fma")
#define CS_LANES 16
#include "counterswarm/fused/kernels_impl.inc"
#undef CS_LANES
#pragma GCC pop_options
}  // namespace avx512

namespace avx2 {
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#define CS_LANES 8
#include "counterswarm/fused/kernels_impl.inc"
#undef CS_LANES
#pragma GCC pop_options
}  // namespace avx2

namespace baseline {
#define CS_LANES 4
#include "counterswarm/fused/kernels_impl.inc"
#undef CS_LANES
}  // namespace baseline

bool Supports(Isa isa) {
  __builtin_cpu_init();
  switch (isa) {
    case Isa::kAvx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("fma");
    case Isa::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case Isa::kBaseline:
      return true;
  }
  return false;
}

const Table& TableOf(Isa isa) {
  switch (isa) {
    case Isa::kAvx512: return avx512::kTable;
    case Isa::kAvx2: return avx2::kTable;
    case Isa::kBaseline: break;
  }
  return baseline::kTable;
}

Isa StartupIsa() {
  if (const char* s = std::getenv("COUNTERSWARM_ISA")) {
    const std::string name = s;
    for (Isa isa : {Isa::kBaseline, Isa::kAvx2, Isa::kAvx512}) {
      if (name == IsaName(isa) && Supports(isa)) return isa;
    }
  }
  return BestIsa();
}

struct Active {
  Isa isa = StartupIsa();
  const Table* table = &TableOf(isa);
};
Active& State() {
  static Active active;
  return active;
}

}  // namespace

std::string IsaName(Isa isa) {
  switch (isa) {
    case Isa::kAvx512: return "avx512";
    case Isa::kAvx2: return "avx2";
    case Isa::kBaseline: break;
  }
  return "baseline";
}

Isa BestIsa() {
  if (Supports(Isa::kAvx512)) return Isa::kAvx512;
  if (Supports(Isa::kAvx2)) return Isa::kAvx2;
  return Isa::kBaseline;
}

Isa ActiveIsa() { return State().isa; }

void SetIsa(Isa isa) {
  ThrowUnless(Supports(isa), "this CPU does not support the '{}' kernels", IsaName(isa));
  State().isa = isa;
  State().table = &TableOf(isa);
}

void LinearForward(const float* x, int64_t ldx, int64_t n, int in, const float* wt,
                   const float* b, int out, Act act, float* y, int64_t ldy) {
  State().table->forward(x, ldx, n, in, wt, b, out, act, y, ldy);
}
void LinearInputGrad(const float* dz, int64_t ldz, int64_t n, int out, const float* w, int in,
                     float* dx, int64_t lddx, bool accumulate) {
  State().table->input_grad(dz, ldz, n, out, w, in, dx, lddx, accumulate);
}
void LinearParamGrad(const float* x, int64_t ldx, const float* dz, int64_t ldz, int64_t n,
                     int in, int out, float* dwt, float* db) {
  State().table->param_grad(x, ldx, dz, ldz, n, in, out, dwt, db);
}
void ActivationBackward(Act act, const float* y, int64_t ldy, float* dy, int64_t lddy,
                        int64_t n, int out) {
  State().table->act_backward(act, y, ldy, dy, lddy, n, out);
}
void AttentionForward(int64_t n, const int32_t* segq, const int32_t* segk,
                      const int32_t* alpha_at, const float* q, const float* k, const float* v,
                      int d, float scale, float* alpha, float* e) {
  State().table->attention_forward(n, segq, segk, alpha_at, q, k, v, d, scale, alpha, e);
}
void AttentionBackward(int64_t n, const int32_t* segq, const int32_t* segk,
                       const int32_t* alpha_at, const float* q, const float* k, const float* v,
                       const float* alpha, const float* de, int d, float scale, float* dq,
                       float* dk, float* dv) {
  State().table->attention_backward(n, segq, segk, alpha_at, q, k, v, alpha, de, d, scale, dq,
                                    dk, dv);
}
void SegmentMean(const float* x, const int32_t* seg, int64_t n, int d, float* dst, int64_t ld) {
  State().table->segment_mean(x, seg, n, d, dst, ld);
}
void SegmentMeanGrad(const float* g, int64_t ldg, const int32_t* seg, int64_t n, int d,
                     float* dx) {
  State().table->segment_mean_grad(g, ldg, seg, n, d, dx);
}
void TanhInPlace(float* x, int64_t n) { State().table->tanh(x, n); }
void ExpInPlace(float* x, int64_t n) { State().table->exp(x, n); }
float TanhApprox(float x) { return baseline::TanhScalar(x); }
float ExpApprox(float x) { return baseline::ExpScalar(x); }

}  // namespace counterswarm::fused
