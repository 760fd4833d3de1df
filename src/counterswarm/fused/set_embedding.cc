#include "counterswarm/fused/set_embedding.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "counterswarm/common/check.h"

namespace counterswarm::fused {
namespace {

// The present elements (mask > 0.5) of rows idx[0..n) of a set, packed row after row
// (with a zero row first per sample when `self_row`, the attention's own query). Returns the
// packed rows; seg[s] is sample s's first row, seg[n] the total.
constexpr int64_t kPrefetchAhead = 16;

const float* Pack(const float* set, const float* mask, int slots, int dim, const int64_t* idx,
                  int64_t n, bool self_row, Arena<float>& floats, Arena<int32_t>& ints,
                  int32_t** seg_out) {
  int32_t* seg = ints.Take(static_cast<size_t>(n) + 1);
  float* out = floats.Take(static_cast<size_t>(n) * (slots + (self_row ? 1 : 0)) * dim);
  int32_t rows = 0;
  for (int64_t s = 0; s < n; ++s) {
    seg[s] = rows;
    if (self_row) {
      std::fill_n(out + int64_t{rows} * dim, dim, 0.f);
      ++rows;
    }
    const int64_t r = idx[s];
    // Minibatch rows are scattered over a rollout larger than the caches: fetch every
    // cache line of a row (and its mask) well ahead; the loop is bound by memory latency.
    if (slots > 0 && s + kPrefetchAhead < n) {
      const int64_t ahead = idx[s + kPrefetchAhead];
      __builtin_prefetch(mask + ahead * slots);
      const char* row = reinterpret_cast<const char*>(set + ahead * slots * dim);
      for (int64_t b = 0; b < int64_t{slots} * dim * 4; b += 64) __builtin_prefetch(row + b);
    }
    for (int j = 0; j < slots; ++j) {
      if (mask[r * slots + j] > 0.5f) {
        // A loop, not memcpy: a few floats per element, where a library call costs more.
        const float* src = set + (r * slots + j) * dim;
        float* dst = out + int64_t{rows} * dim;
        for (int c = 0; c < dim; ++c) dst[c] = src[c];
        ++rows;
      }
    }
  }
  seg[n] = rows;
  *seg_out = seg;
  return out;
}

// The gradient of SegmentMean, into a fresh arena buffer.
float* SegmentMeanGradOf(const float* g, int64_t ld_g, const int32_t* seg, int64_t n, int d,
                         Arena<float>& floats) {
  float* dx = floats.Take(static_cast<size_t>(seg[n]) * d);
  SegmentMeanGrad(g, ld_g, seg, n, d, dx);
  return dx;
}

void CopySelf(const SetInput& in, const int64_t* idx, int64_t n, float* dst, int64_t ld) {
  const int sd = in.dims.self_dim;
  for (int64_t s = 0; s < n; ++s) {
    const float* src = in.self + idx[s] * sd;
    for (int c = 0; c < sd; ++c) dst[s * ld + c] = src[c];
  }
}

// ---------------------------------------------------------------- concat

class Concat : public SetEmbedding {
 public:
  Concat(const EmbeddingSpec& spec, const Dims& dims, const std::string& prefix,
         ParamTable* table, size_t* copies)
      : dims_(dims),
        in_(dims.self_dim + dims.max_mates * dims.mate_dim + dims.max_foes * dims.foe_dim),
        mlp_(table, copies, prefix + ".mlp", in_, spec.hidden, spec.hidden_layers - 1,
             spec.hidden, spec.act, true) {}
  int output_dim() const override { return mlp_.out(); }
  std::string kind() const override { return "concat"; }

  const float* Forward(const Weights& w, Arena<float>& floats, Arena<int32_t>&,
                       const SetInput& in, const int64_t* idx, int64_t n,
                       EmbeddingTape* tape) const override {
    float* x = floats.Take(static_cast<size_t>(n) * in_);
    CopySelf(in, idx, n, x, in_);
    const int m = dims_.max_mates * dims_.mate_dim, o = dims_.max_foes * dims_.foe_dim;
    for (int64_t s = 0; s < n; ++s) {
      const int64_t r = idx[s];
      float* row = x + s * in_ + dims_.self_dim;
      // Absent entries are zeroed (× mask, as the libtorch embedding does).
      for (int c = 0; c < m; ++c) {
        row[c] = in.mates[r * m + c] * in.mate_mask[r * dims_.max_mates + c / dims_.mate_dim];
      }
      row += m;
      for (int c = 0; c < o; ++c) {
        row[c] = in.foes[r * o + c] * in.foe_mask[r * dims_.max_foes + c / dims_.foe_dim];
      }
    }
    tape->n = n;
    tape->out = mlp_.Forward(w, floats, x, in_, n, &tape->net[0]);
    return tape->out;
  }
  void Backward(const Weights& w, Arena<float>& floats, const EmbeddingTape& tape, float* dout,
                float* grad) const override {
    mlp_.Backward(w, floats, tape.net[0], dout, grad);
  }
  void RefreshCopies(const float* params, float* copies) const override {
    mlp_.RefreshCopies(params, copies);
  }
  double Flops(const EmbeddingTape& tape) const override { return mlp_.Flops(tape.n); }

 private:
  Dims dims_;
  int in_;
  Mlp mlp_;
};

// ---------------------------------------------------------------- mean

class Mean : public SetEmbedding {
 public:
  Mean(const EmbeddingSpec& spec, const Dims& dims, const std::string& prefix, ParamTable* table,
       size_t* copies)
      : dims_(dims),
        d_(spec.set_dim),
        phi_foe_(table, copies, prefix + ".phi_foe", dims.foe_dim, spec.set_dim, spec.phi_layers,
                 spec.set_dim, spec.act, false),
        phi_mate_(table, copies, prefix + ".phi_mate", dims.mate_dim, spec.set_dim,
                  spec.phi_layers, spec.set_dim, spec.act, false),
        h_(table, copies, prefix + ".h", dims.self_dim + 2 * spec.set_dim, spec.hidden,
           spec.hidden_layers - 1, spec.hidden, spec.act, true) {}
  int output_dim() const override { return h_.out(); }
  std::string kind() const override { return "mean"; }

  const float* Forward(const Weights& w, Arena<float>& floats, Arena<int32_t>& ints,
                       const SetInput& in, const int64_t* idx, int64_t n,
                       EmbeddingTape* tape) const override {
    const float* xf = Pack(in.foes, in.foe_mask, dims_.max_foes, dims_.foe_dim, idx, n, false,
                           floats, ints, &tape->seg[0]);
    const float* xm = Pack(in.mates, in.mate_mask, dims_.max_mates, dims_.mate_dim, idx, n,
                           false, floats, ints, &tape->seg[1]);
    const float* f = phi_foe_.Forward(w, floats, xf, dims_.foe_dim, tape->seg[0][n], &tape->net[0]);
    const float* m =
        phi_mate_.Forward(w, floats, xm, dims_.mate_dim, tape->seg[1][n], &tape->net[1]);
    const int hin = h_.in();
    float* x = floats.Take(static_cast<size_t>(n) * hin);
    CopySelf(in, idx, n, x, hin);
    SegmentMean(f, tape->seg[0], n, d_, x + dims_.self_dim, hin);
    SegmentMean(m, tape->seg[1], n, d_, x + dims_.self_dim + d_, hin);
    tape->n = n;
    tape->out = h_.Forward(w, floats, x, hin, n, &tape->net[2]);
    return tape->out;
  }
  void Backward(const Weights& w, Arena<float>& floats, const EmbeddingTape& tape, float* dout,
                float* grad) const override {
    const int64_t n = tape.n;
    const int hin = h_.in();
    float* dx = floats.Take(static_cast<size_t>(n) * hin);
    h_.Backward(w, floats, tape.net[2], dout, grad, dx, hin, false);
    float* df = SegmentMeanGradOf(dx + dims_.self_dim, hin, tape.seg[0], n, d_, floats);
    phi_foe_.Backward(w, floats, tape.net[0], df, grad);
    float* dm = SegmentMeanGradOf(dx + dims_.self_dim + d_, hin, tape.seg[1], n, d_, floats);
    phi_mate_.Backward(w, floats, tape.net[1], dm, grad);
  }
  void RefreshCopies(const float* params, float* copies) const override {
    for (const Mlp* m : {&phi_foe_, &phi_mate_, &h_}) m->RefreshCopies(params, copies);
  }
  double Flops(const EmbeddingTape& t) const override {
    return phi_foe_.Flops(t.seg[0][t.n]) + phi_mate_.Flops(t.seg[1][t.n]) + h_.Flops(t.n);
  }

 private:
  Dims dims_;
  int d_;
  Mlp phi_foe_, phi_mate_, h_;
};

// ---------------------------------------------------------------- attention

class Attention : public SetEmbedding {
 public:
  Attention(const EmbeddingSpec& spec, const Dims& dims, const std::string& prefix,
            ParamTable* table, size_t* copies)
      : dims_(dims),
        d_(spec.set_dim),
        scale_(static_cast<float>(std::sqrt(static_cast<double>(spec.set_dim)))),
        f_query_(table, copies, prefix + ".f_query", dims.mate_dim, spec.set_dim,
                 spec.phi_layers, spec.set_dim, spec.act, false),
        f_key_(table, copies, prefix + ".f_key", dims.foe_dim, spec.set_dim, spec.phi_layers,
               spec.set_dim, spec.act, false),
        f_value_(table, copies, prefix + ".f_value", dims.foe_dim, spec.set_dim,
                 spec.phi_layers, spec.set_dim, spec.act, false),
        h_(table, copies, prefix + ".h", dims.self_dim + 2 * spec.set_dim, spec.hidden,
           spec.hidden_layers - 1, spec.hidden, spec.act, true) {
    ThrowUnless(dims.max_foes <= 256, "fused attention: at most 256 attacker slots, got {}",
                dims.max_foes);
  }
  int output_dim() const override { return h_.out(); }
  std::string kind() const override { return "attention"; }

  const float* Forward(const Weights& w, Arena<float>& floats, Arena<int32_t>& ints,
                       const SetInput& in, const int64_t* idx, int64_t n,
                       EmbeddingTape* tape) const override {
    // Queries: the agent itself (a zero relative position) first, then its present mates.
    const float* xq = Pack(in.mates, in.mate_mask, dims_.max_mates, dims_.mate_dim, idx, n, true,
                           floats, ints, &tape->seg[0]);
    const float* xk = Pack(in.foes, in.foe_mask, dims_.max_foes, dims_.foe_dim, idx, n, false,
                           floats, ints, &tape->seg[1]);
    const int32_t* segq = tape->seg[0];
    const int32_t* segk = tape->seg[1];
    tape->q = f_query_.Forward(w, floats, xq, dims_.mate_dim, segq[n], &tape->net[0]);
    tape->k = f_key_.Forward(w, floats, xk, dims_.foe_dim, segk[n], &tape->net[1]);
    tape->v = f_value_.Forward(w, floats, xk, dims_.foe_dim, segk[n], &tape->net[2]);
    int32_t* at = ints.Take(static_cast<size_t>(n) + 1);
    at[0] = 0;
    for (int64_t s = 0; s < n; ++s) {
      at[s + 1] = at[s] + (segq[s + 1] - segq[s]) * (segk[s + 1] - segk[s]);
    }
    tape->alpha_at = at;
    tape->alpha = floats.Take(static_cast<size_t>(at[n]));
    tape->e = floats.Take(static_cast<size_t>(segq[n]) * d_);
    AttentionForward(n, segq, segk, at, tape->q, tape->k, tape->v, d_, scale_, tape->alpha,
                     tape->e);
    const int hin = h_.in();
    float* x = floats.Take(static_cast<size_t>(n) * hin);
    CopySelf(in, idx, n, x, hin);
    for (int64_t s = 0; s < n; ++s) {
      std::memcpy(x + s * hin + dims_.self_dim, tape->e + int64_t{segq[s]} * d_,
                  sizeof(float) * d_);
    }
    SegmentMean(tape->e, segq, n, d_, x + dims_.self_dim + d_, hin);
    tape->n = n;
    tape->out = h_.Forward(w, floats, x, hin, n, &tape->net[3]);
    return tape->out;
  }

  void Backward(const Weights& w, Arena<float>& floats, const EmbeddingTape& tape, float* dout,
                float* grad) const override {
    const int64_t n = tape.n;
    const int hin = h_.in();
    const int32_t* segq = tape.seg[0];
    const int32_t* segk = tape.seg[1];
    float* dx = floats.Take(static_cast<size_t>(n) * hin);
    h_.Backward(w, floats, tape.net[3], dout, grad, dx, hin, false);
    // ∂L/∂e: the pool's share on every query row, the own row's on the first.
    float* de = SegmentMeanGradOf(dx + dims_.self_dim + d_, hin, segq, n, d_, floats);
    for (int64_t s = 0; s < n; ++s) {
      float* row = de + int64_t{segq[s]} * d_;
      const float* g = dx + s * hin + dims_.self_dim;
      for (int c = 0; c < d_; ++c) row[c] += g[c];
    }
    float* dq = floats.Take(static_cast<size_t>(segq[n]) * d_);
    float* dk = floats.Take(static_cast<size_t>(segk[n]) * d_);
    float* dv = floats.Take(static_cast<size_t>(segk[n]) * d_);
    AttentionBackward(n, segq, segk, tape.alpha_at, tape.q, tape.k, tape.v, tape.alpha, de, d_,
                      scale_, dq, dk, dv);
    f_query_.Backward(w, floats, tape.net[0], dq, grad);
    f_key_.Backward(w, floats, tape.net[1], dk, grad);
    f_value_.Backward(w, floats, tape.net[2], dv, grad);
  }
  void RefreshCopies(const float* params, float* copies) const override {
    for (const Mlp* m : {&f_query_, &f_key_, &f_value_, &h_}) m->RefreshCopies(params, copies);
  }
  double Flops(const EmbeddingTape& t) const override {
    // Scores q·k and the weighted sum α·v: 2·d each per (query, key) pair.
    return f_query_.Flops(t.seg[0][t.n]) + f_key_.Flops(t.seg[1][t.n]) +
           f_value_.Flops(t.seg[1][t.n]) + h_.Flops(t.n) + 4.0 * t.alpha_at[t.n] * d_;
  }

 private:
  Dims dims_;
  int d_;
  float scale_;
  Mlp f_query_, f_key_, f_value_, h_;
};

}  // namespace

std::unique_ptr<SetEmbedding> MakeSetEmbedding(const EmbeddingSpec& spec, const Dims& dims,
                                               const std::string& prefix, ParamTable* table,
                                               size_t* copies) {
  if (spec.kind == "concat") return std::make_unique<Concat>(spec, dims, prefix, table, copies);
  if (spec.kind == "mean") return std::make_unique<Mean>(spec, dims, prefix, table, copies);
  if (spec.kind == "attention") {
    return std::make_unique<Attention>(spec, dims, prefix, table, copies);
  }
  throw Error(fmt::format("the fused backend has no embedding '{}' (it has concat, mean, "
                          "attention); set model.backend = \"torch\"",
                          spec.kind));
}

}  // namespace counterswarm::fused
