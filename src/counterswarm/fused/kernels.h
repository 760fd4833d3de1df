// The arithmetic of the fused backend (docs/performance.md, "Fused networks"): dense layers
// on row-major sample batches, their gradients, and vectorisable tanh/exp.
//
// Every kernel exists three times, compiled for AVX-512, AVX2+FMA and baseline x86-64 from
// one source (kernels_impl.inc under `#pragma GCC target`, vectors of each set's width), and
// the fastest one the running CPU supports is picked once at start-up. The variants compute
// the same formula per output; they differ in rounding (FMA contraction, summation blocks).
//
// Layouts: a batch is n rows of `in` floats, row stride `ld` (≥ in). A dense layer keeps its
// weights transposed, Wt (in × out, row-major), so that one output row is a sum of weight rows
// scaled by the inputs (vectorised over the outputs); the input gradient uses W (out × in).
#pragma once

#include <cstdint>
#include <string>

namespace counterswarm::fused {

enum class Act { kNone, kTanh, kRelu };

/// Instruction sets the kernels are built for.
enum class Isa { kBaseline, kAvx2, kAvx512 };

/// The variant in use ("avx512", "avx2" or "baseline").
std::string IsaName(Isa isa);
Isa ActiveIsa();
/// Best variant this CPU runs (AVX-512 needs F/VL/DQ/BW, AVX2 needs FMA too).
Isa BestIsa();
/// Switches the variant (tests and benchmarks compare them); throws Error when the CPU
/// lacks it. COUNTERSWARM_ISA=baseline|avx2|avx512 sets it at start-up.
void SetIsa(Isa isa);

/// y = act(x · Wt + b): x (n × in, stride ldx), wt (in × out), b (out), y (n × out, stride ldy).
void LinearForward(const float* x, int64_t ldx, int64_t n, int in, const float* wt,
                   const float* b, int out, Act act, float* y, int64_t ldy);

/// dx (+)= dz · W: dz (n × out, stride ldz), w (out × in), dx (n × in, stride lddx);
/// accumulates into dx when `accumulate`, else overwrites it.
void LinearInputGrad(const float* dz, int64_t ldz, int64_t n, int out, const float* w, int in,
                     float* dx, int64_t lddx, bool accumulate);

/// dwt += xᵀ · dz (in × out) and db += Σ_rows dz (out); x (n × in, stride ldx).
void LinearParamGrad(const float* x, int64_t ldx, const float* dz, int64_t ldz, int64_t n,
                     int in, int out, float* dwt, float* db);

/// dy ← dy ⊙ act'(from y = act(z)) over n × out values (strides ld).
void ActivationBackward(Act act, const float* y, int64_t ldy, float* dy, int64_t lddy,
                        int64_t n, int out);

/// Attention of n samples at once (fused/set_embedding.cc): sample s has queries
/// q rows [segq[s], segq[s+1]) and keys/values k, v rows [segk[s], segk[s+1]) (d floats per
/// row); its weights α (nq × nk, row-major) start at alpha + alpha_at[s]. Writes
/// α_ij = softmax_j(q_i·k_j / scale) and e_i = Σ_j α_ij v_j (e has q's rows; 0 when nk = 0).
void AttentionForward(int64_t n, const int32_t* segq, const int32_t* segk,
                      const int32_t* alpha_at, const float* q, const float* k, const float* v,
                      int d, float scale, float* alpha, float* e);
/// Its gradients given de = ∂L/∂e: dq, dk, dv (overwritten, rows as q, k, v).
void AttentionBackward(int64_t n, const int32_t* segq, const int32_t* segk,
                       const int32_t* alpha_at, const float* q, const float* k, const float* v,
                       const float* alpha, const float* de, int d, float scale, float* dq,
                       float* dk, float* dv);

/// dst row s (stride ld) = mean of x rows [seg[s], seg[s+1]) (d floats each); 0 when empty.
void SegmentMean(const float* x, const int32_t* seg, int64_t n, int d, float* dst, int64_t ld);
/// Its gradient: dx row r of segment s = g row s (stride ldg) / max(1, segment size).
void SegmentMeanGrad(const float* g, int64_t ldg, const int32_t* seg, int64_t n, int d,
                     float* dx);

/// tanh over n contiguous values, in place (rational approximation, |error| < 2e-7).
void TanhInPlace(float* x, int64_t n);
/// exp over n contiguous values, in place (|relative error| < 3e-7; x < −87 gives ≈ 0).
void ExpInPlace(float* x, int64_t n);

/// Scalar forms of the same approximations.
float TanhApprox(float x);
float ExpApprox(float x);

}  // namespace counterswarm::fused
