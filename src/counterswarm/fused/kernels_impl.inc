// The fused kernels' bodies, included once per instruction set by kernels.cc inside a
// namespace and a `#pragma GCC target` region, with CS_LANES the floats per vector of that
// set (16 AVX-512, 8 AVX2, 4 SSE2). Vectors are GCC vector extensions of exactly the
// hardware width: a wider generic vector would be split by the compiler through the stack
// (measured 40x slower on AVX2). Everything here has internal linkage, so the three copies
// never meet in the linker. Not a header of its own: do not include it elsewhere.

constexpr int kLanes = CS_LANES;
using V = float __attribute__((vector_size(kLanes * sizeof(float))));
using VI = int32_t __attribute__((vector_size(kLanes * sizeof(int32_t))));

CS_INLINE V Load(const float* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
CS_INLINE void Store(float* p, V v) { std::memcpy(p, &v, sizeof v); }
CS_INLINE V Splat(float x) { return V{} + x; }

// tanh: the 13/6 rational approximation Eigen uses (clamped at ±7.9, where it is ±1 in
// float), exact (x) for |x| < 4e-4.
CS_INLINE V Tanh(V a) {
  const V hi = Splat(7.90531110763549805f), lo = -hi;
  V x = a > hi ? hi : a;
  x = x < lo ? lo : x;
  const V x2 = x * x;
  V p = x2 * -2.76076847742355e-16f + 2.00018790482477e-13f;
  p = x2 * p + -8.60467152213735e-11f;
  p = x2 * p + 5.12229709037114e-08f;
  p = x2 * p + 1.48572235717979e-05f;
  p = x2 * p + 6.37261928875436e-04f;
  p = x2 * p + 4.89352455891786e-03f;
  p = x * p;
  V q = x2 * 1.19825839466702e-06f + 1.18534705686654e-04f;
  q = x2 * q + 2.26843463243900e-03f;
  q = x2 * q + 4.89352518554385e-03f;
  const V small = Splat(0.0004f);
  const V abs_a = a < 0 ? -a : a;
  return abs_a < small ? a : p / q;
}

CS_INLINE float TanhScalar(float a) {
  const float x = a > 7.90531110763549805f ? 7.90531110763549805f
                  : a < -7.90531110763549805f ? -7.90531110763549805f
                                              : a;
  const float x2 = x * x;
  float p = x2 * -2.76076847742355e-16f + 2.00018790482477e-13f;
  p = x2 * p + -8.60467152213735e-11f;
  p = x2 * p + 5.12229709037114e-08f;
  p = x2 * p + 1.48572235717979e-05f;
  p = x2 * p + 6.37261928875436e-04f;
  p = x2 * p + 4.89352455891786e-03f;
  p = x * p;
  float q = x2 * 1.19825839466702e-06f + 1.18534705686654e-04f;
  q = x2 * q + 2.26843463243900e-03f;
  q = x2 * q + 4.89352518554385e-03f;
  return std::fabs(a) < 0.0004f ? a : p / q;
}

// exp: Cephes' expf (range reduction by ln 2 in two parts, degree-6 polynomial, 2^n by
// exponent bits); the input is clamped to [−87, 88] so 2^n stays a normal float.
CS_INLINE float ExpScalar(float x) {
  x = x < -87.0f ? -87.0f : (x > 88.0f ? 88.0f : x);
  // Round to nearest by the 1.5·2^23 trick (no SSE4.1 round instruction needed).
  const float n = (x * 1.44269504088896341f + 12582912.0f) - 12582912.0f;
  float r = x - n * 0.693359375f;
  r = r - n * -2.12194440e-4f;
  float p = 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  const float y = p * r * r + r + 1.0f;
  const int32_t e = (static_cast<int32_t>(n) + 127) << 23;
  return y * std::bit_cast<float>(e);
}

CS_INLINE V ExpVec(V x) {
  const V lo = Splat(-87.0f), hi = Splat(88.0f);
  x = x < lo ? lo : x;
  x = x > hi ? hi : x;
  const V n = (x * 1.44269504088896341f + 12582912.0f) - 12582912.0f;
  V r = x - n * 0.693359375f;
  r = r - n * -2.12194440e-4f;
  V p = Splat(1.9875691500e-4f);
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  const V y = p * r * r + r + 1.0f;
  const VI e = (__builtin_convertvector(n, VI) + 127) << 23;
  V scale;
  std::memcpy(&scale, &e, sizeof scale);
  return y * scale;
}

template <Act A>
CS_INLINE V Activate(V z) {
  if constexpr (A == Act::kTanh) return Tanh(z);
  if constexpr (A == Act::kRelu) return z > 0 ? z : V{};
  return z;
}
template <Act A>
CS_INLINE float ActivateScalar(float z) {
  if constexpr (A == Act::kTanh) return TanhScalar(z);
  if constexpr (A == Act::kRelu) return z > 0 ? z : 0.f;
  return z;
}

// ---------------------------------------------------------------- y = act(x·Wt + b)

// R rows × NB·16 outputs at a time, accumulators in registers. `init` (R rows of y, or null)
// is added instead of the bias (accumulating input gradients).
template <int NB, int R, Act A>
CS_INLINE void ForwardBlock(const float* x, int64_t ldx, int in, const float* wt,
                            const float* b, int out, float* y, int64_t ldy, bool accumulate) {
  V acc[R][NB];
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c < NB; ++c) {
      acc[r][c] = accumulate ? Load(y + r * ldy + c * kLanes)
                  : b        ? Load(b + c * kLanes)
                             : V{};
    }
  }
  for (int k = 0; k < in; ++k) {
    V w[NB];
    for (int c = 0; c < NB; ++c) w[c] = Load(wt + int64_t{k} * out + c * kLanes);
    for (int r = 0; r < R; ++r) {
      const float xv = x[r * ldx + k];
      for (int c = 0; c < NB; ++c) acc[r][c] += xv * w[c];
    }
  }
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c < NB; ++c) Store(y + r * ldy + c * kLanes, Activate<A>(acc[r][c]));
  }
}

// Dot product and axpy over d floats: whole vectors, then a scalar tail.
CS_INLINE float Dot(const float* a, const float* b, int d) {
  int c = 0;
  float s = 0.f;
  if (d >= kLanes) {
    V acc{};
    for (; c + kLanes <= d; c += kLanes) acc += Load(a + c) * Load(b + c);
    for (int l = 0; l < kLanes; ++l) s += acc[l];
  }
  for (; c < d; ++c) s += a[c] * b[c];
  return s;
}
CS_INLINE void Axpy(float alpha, const float* x, float* y, int d) {
  int c = 0;
  for (; c + kLanes <= d; c += kLanes) Store(y + c, Load(y + c) + alpha * Load(x + c));
  for (; c < d; ++c) y[c] += alpha * x[c];
}

// The outputs that do not fill a vector (out % 16, e.g. the 1-4 outputs of a value or μ
// head): their weight columns are copied contiguous once, then each output is a vector dot
// product over the inputs (a scalar loop would be one long dependency chain).
template <Act A>
CS_INLINE void ForwardTail(const float* x, int64_t ldx, int64_t n, int in, const float* wt,
                           const float* b, int out, int j0, float* y, int64_t ldy,
                           bool accumulate) {
  constexpr int kMaxIn = 512;
  float cols[kLanes * kMaxIn];  // (out − j0) × in, at most 15 × 512
  const bool copy = in <= kMaxIn;
  if (copy) {
    for (int j = j0; j < out; ++j) {
      for (int k = 0; k < in; ++k) cols[(j - j0) * in + k] = wt[int64_t{k} * out + j];
    }
  }
  for (int64_t i = 0; i < n; ++i) {
    const float* xi = x + i * ldx;
    float* yi = y + i * ldy;
    for (int j = j0; j < out; ++j) {
      float s = accumulate ? yi[j] : b ? b[j] : 0.f;
      if (copy) {
        s += Dot(xi, cols + (j - j0) * in, in);
      } else {
        for (int k = 0; k < in; ++k) s += xi[k] * wt[int64_t{k} * out + j];
      }
      yi[j] = ActivateScalar<A>(s);
    }
  }
}

template <int NB, Act A>
CS_INLINE void ForwardRows(const float* x, int64_t ldx, int64_t n, int in, const float* wt,
                           const float* b, int out, int j0, float* y, int64_t ldy,
                           bool accumulate) {
  // AVX-512's 32 registers hold twice the accumulator rows of AVX2's (or SSE's) 16.
  constexpr int R = kLanes == 16 ? (NB == 1 ? 8 : NB == 2 ? 6 : 4) : (NB == 1 ? 8 : NB == 2 ? 4 : 2);
  int64_t i = 0;
  for (; i + R <= n; i += R) {
    ForwardBlock<NB, R, A>(x + i * ldx, ldx, in, wt + j0, b ? b + j0 : nullptr, out,
                           y + i * ldy + j0, ldy, accumulate);
  }
  for (; i < n; ++i) {
    ForwardBlock<NB, 1, A>(x + i * ldx, ldx, in, wt + j0, b ? b + j0 : nullptr, out,
                           y + i * ldy + j0, ldy, accumulate);
  }
}

template <Act A>
CS_INLINE void ForwardAct(const float* x, int64_t ldx, int64_t n, int in, const float* wt,
                          const float* b, int out, float* y, int64_t ldy, bool accumulate) {
  int j0 = 0;
  // Column panels of 64, then 32 and 16 outputs, then a scalar tail.
  for (; j0 + 4 * kLanes <= out; j0 += 4 * kLanes) {
    ForwardRows<4, A>(x, ldx, n, in, wt, b, out, j0, y, ldy, accumulate);
  }
  if (j0 + 2 * kLanes <= out) {
    ForwardRows<2, A>(x, ldx, n, in, wt, b, out, j0, y, ldy, accumulate);
    j0 += 2 * kLanes;
  }
  if (j0 + kLanes <= out) {
    ForwardRows<1, A>(x, ldx, n, in, wt, b, out, j0, y, ldy, accumulate);
    j0 += kLanes;
  }
  if (j0 < out) ForwardTail<A>(x, ldx, n, in, wt, b, out, j0, y, ldy, accumulate);
}

CS_INLINE void LinearForwardImpl(const float* x, int64_t ldx, int64_t n, int in,
                                 const float* wt, const float* b, int out, Act act, float* y,
                                 int64_t ldy) {
  switch (act) {
    case Act::kTanh: return ForwardAct<Act::kTanh>(x, ldx, n, in, wt, b, out, y, ldy, false);
    case Act::kRelu: return ForwardAct<Act::kRelu>(x, ldx, n, in, wt, b, out, y, ldy, false);
    case Act::kNone: return ForwardAct<Act::kNone>(x, ldx, n, in, wt, b, out, y, ldy, false);
  }
}

CS_INLINE void LinearInputGradImpl(const float* dz, int64_t ldz, int64_t n, int out,
                                   const float* w, int in, float* dx, int64_t lddx,
                                   bool accumulate) {
  // dx = dz · W is the forward product with W (out × in) in the role of Wt.
  ForwardAct<Act::kNone>(dz, ldz, n, out, w, nullptr, in, dx, lddx, accumulate);
}

// ---------------------------------------------------------------- dWt += xᵀ·dz, db += Σ dz

template <int NB, int KB>
CS_INLINE void ParamGradBlock(const float* x, int64_t ldx, const float* dz, int64_t ldz,
                              int64_t n, int k0, int kb, int out, int j0, float* dwt) {
  V acc[KB][NB] = {};
  for (int64_t i = 0; i < n; ++i) {
    V g[NB];
    for (int c = 0; c < NB; ++c) g[c] = Load(dz + i * ldz + j0 + c * kLanes);
    const float* xi = x + i * ldx + k0;
    for (int kk = 0; kk < KB; ++kk) {
      if (kk < kb) {
        const float xv = xi[kk];
        for (int c = 0; c < NB; ++c) acc[kk][c] += xv * g[c];
      }
    }
  }
  for (int kk = 0; kk < kb; ++kk) {
    float* row = dwt + int64_t{k0 + kk} * out + j0;
    for (int c = 0; c < NB; ++c) Store(row + c * kLanes, Load(row + c * kLanes) + acc[kk][c]);
  }
}

template <int NB>
CS_INLINE void ParamGradPanel(const float* x, int64_t ldx, const float* dz, int64_t ldz,
                              int64_t n, int in, int out, int j0, float* dwt) {
  constexpr int KB = kLanes == 16 ? (NB == 1 ? 8 : NB == 2 ? 6 : 4) : (NB == 1 ? 8 : NB == 2 ? 4 : 2);
  for (int k0 = 0; k0 < in; k0 += KB) {
    ParamGradBlock<NB, KB>(x, ldx, dz, ldz, n, k0, in - k0 < KB ? in - k0 : KB, out, j0, dwt);
  }
}

CS_INLINE void LinearParamGradImpl(const float* x, int64_t ldx, const float* dz, int64_t ldz,
                                   int64_t n, int in, int out, float* dwt, float* db) {
  int j0 = 0;
  for (; j0 + 4 * kLanes <= out; j0 += 4 * kLanes) ParamGradPanel<4>(x, ldx, dz, ldz, n, in, out, j0, dwt);
  if (j0 + 2 * kLanes <= out) {
    ParamGradPanel<2>(x, ldx, dz, ldz, n, in, out, j0, dwt);
    j0 += 2 * kLanes;
  }
  if (j0 + kLanes <= out) {
    ParamGradPanel<1>(x, ldx, dz, ldz, n, in, out, j0, dwt);
    j0 += kLanes;
  }
  // Outputs that do not fill a vector: vectorised over the inputs instead.
  for (int j = j0; j < out; ++j) {
    int k0 = 0;
    for (; k0 + kLanes <= in; k0 += kLanes) {
      V acc{};
      for (int64_t i = 0; i < n; ++i) acc += Load(x + i * ldx + k0) * dz[i * ldz + j];
      for (int l = 0; l < kLanes; ++l) dwt[int64_t{k0 + l} * out + j] += acc[l];
    }
    if (k0 < in) {
      float acc[kLanes] = {};
      for (int64_t i = 0; i < n; ++i) {
        const float g = dz[i * ldz + j];
        for (int k = k0; k < in; ++k) acc[k - k0] += x[i * ldx + k] * g;
      }
      for (int k = k0; k < in; ++k) dwt[int64_t{k} * out + j] += acc[k - k0];
    }
  }
  // Bias: column sums, in row order.
  int j = 0;
  for (; j + kLanes <= out; j += kLanes) {
    V s{};
    for (int64_t i = 0; i < n; ++i) s += Load(dz + i * ldz + j);
    Store(db + j, Load(db + j) + s);
  }
  for (; j < out; ++j) {
    float s = 0.f;
    for (int64_t i = 0; i < n; ++i) s += dz[i * ldz + j];
    db[j] += s;
  }
}

// ---------------------------------------------------------------- elementwise

CS_INLINE void ActivationBackwardImpl(Act act, const float* y, int64_t ldy, float* dy,
                                      int64_t lddy, int64_t n, int out) {
  if (act == Act::kNone) return;
  for (int64_t i = 0; i < n; ++i) {
    const float* yi = y + i * ldy;
    float* gi = dy + i * lddy;
    if (act == Act::kTanh) {
      for (int j = 0; j < out; ++j) gi[j] *= 1.f - yi[j] * yi[j];
    } else {
      for (int j = 0; j < out; ++j) gi[j] = yi[j] > 0.f ? gi[j] : 0.f;
    }
  }
}

CS_INLINE void TanhInPlaceImpl(float* x, int64_t n) {
  int64_t i = 0;
  for (; i + kLanes <= n; i += kLanes) Store(x + i, Tanh(Load(x + i)));
  for (; i < n; ++i) x[i] = TanhScalar(x[i]);
}

CS_INLINE void ExpInPlaceImpl(float* x, int64_t n) {
  int64_t i = 0;
  for (; i + kLanes <= n; i += kLanes) Store(x + i, ExpVec(Load(x + i)));
  for (; i < n; ++i) x[i] = ExpScalar(x[i]);
}

// ---------------------------------------------------------------- attention

CS_INLINE void AttentionForwardImpl(int64_t n, const int32_t* segq, const int32_t* segk,
                                    const int32_t* alpha_at, const float* q, const float* k,
                                    const float* v, int d, float scale, float* alpha,
                                    float* e) {
  // Scores minus their row maximum, then one vectorised exp over all of them.
  for (int64_t s = 0; s < n; ++s) {
    const int nk = segk[s + 1] - segk[s];
    float* a = alpha + alpha_at[s];
    for (int i = segq[s]; i < segq[s + 1]; ++i, a += nk) {
      float m = -3.4e38f;
      for (int j = 0; j < nk; ++j) {
        a[j] = Dot(q + int64_t{i} * d, k + int64_t{segk[s] + j} * d, d) / scale;
        m = a[j] > m ? a[j] : m;
      }
      for (int j = 0; j < nk; ++j) a[j] -= m;
    }
  }
  ExpInPlaceImpl(alpha, alpha_at[n]);
  for (int64_t s = 0; s < n; ++s) {
    const int nk = segk[s + 1] - segk[s];
    float* a = alpha + alpha_at[s];
    for (int i = segq[s]; i < segq[s + 1]; ++i, a += nk) {
      float* ei = e + int64_t{i} * d;
      for (int c = 0; c < d; ++c) ei[c] = 0.f;
      float sum = 0.f;
      for (int j = 0; j < nk; ++j) sum += a[j];
      for (int j = 0; j < nk; ++j) {
        a[j] /= sum;
        Axpy(a[j], v + int64_t{segk[s] + j} * d, ei, d);
      }
    }
  }
}

CS_INLINE void AttentionBackwardImpl(int64_t n, const int32_t* segq, const int32_t* segk,
                                     const int32_t* alpha_at, const float* q, const float* k,
                                     const float* v, const float* alpha, const float* de,
                                     int d, float scale, float* dq, float* dk, float* dv) {
  for (int64_t r = 0; r < int64_t{segq[n]} * d; ++r) dq[r] = 0.f;
  for (int64_t r = 0; r < int64_t{segk[n]} * d; ++r) dk[r] = dv[r] = 0.f;
  float da[256];  // ∂L/∂α of one query row (the caller bounds nk ≤ 256)
  for (int64_t s = 0; s < n; ++s) {
    const int nk = segk[s + 1] - segk[s];
    const float* a = alpha + alpha_at[s];
    for (int i = segq[s]; i < segq[s + 1]; ++i, a += nk) {
      const float* dei = de + int64_t{i} * d;
      float t = 0.f;
      for (int j = 0; j < nk; ++j) {
        const int64_t kj = int64_t{segk[s] + j} * d;
        da[j] = Dot(dei, v + kj, d);
        Axpy(a[j], dei, dv + kj, d);
        t += a[j] * da[j];
      }
      for (int j = 0; j < nk; ++j) {
        const int64_t kj = int64_t{segk[s] + j} * d;
        const float ds = a[j] * (da[j] - t) / scale;
        Axpy(ds, k + kj, dq + int64_t{i} * d, d);
        Axpy(ds, q + int64_t{i} * d, dk + kj, d);
      }
    }
  }
}

// ---------------------------------------------------------------- segment means

CS_INLINE void SegmentMeanImpl(const float* x, const int32_t* seg, int64_t n, int d, float* dst,
                               int64_t ld) {
  for (int64_t s = 0; s < n; ++s) {
    float* o = dst + s * ld;
    for (int c = 0; c < d; ++c) o[c] = 0.f;
    for (int32_t r = seg[s]; r < seg[s + 1]; ++r) Axpy(1.f, x + int64_t{r} * d, o, d);
    const float count = static_cast<float>(seg[s + 1] - seg[s] > 1 ? seg[s + 1] - seg[s] : 1);
    for (int c = 0; c < d; ++c) o[c] /= count;
  }
}

CS_INLINE void SegmentMeanGradImpl(const float* g, int64_t ldg, const int32_t* seg, int64_t n,
                                   int d, float* dx) {
  for (int64_t s = 0; s < n; ++s) {
    const float count = static_cast<float>(seg[s + 1] - seg[s] > 1 ? seg[s + 1] - seg[s] : 1);
    const float* gs = g + s * ldg;
    for (int32_t r = seg[s]; r < seg[s + 1]; ++r) {
      float* row = dx + int64_t{r} * d;
      for (int c = 0; c < d; ++c) row[c] = gs[c] / count;
    }
  }
}


// ---------------------------------------------------------------- this variant's entry points

void Forward(const float* x, int64_t ldx, int64_t n, int in, const float* wt, const float* b,
             int out, Act act, float* y, int64_t ldy) {
  LinearForwardImpl(x, ldx, n, in, wt, b, out, act, y, ldy);
}
void InputGrad(const float* dz, int64_t ldz, int64_t n, int out, const float* w, int in,
               float* dx, int64_t lddx, bool accumulate) {
  LinearInputGradImpl(dz, ldz, n, out, w, in, dx, lddx, accumulate);
}
void ParamGrad(const float* x, int64_t ldx, const float* dz, int64_t ldz, int64_t n, int in,
               int out, float* dwt, float* db) {
  LinearParamGradImpl(x, ldx, dz, ldz, n, in, out, dwt, db);
}
void ActBackward(Act act, const float* y, int64_t ldy, float* dy, int64_t lddy, int64_t n,
                 int out) {
  ActivationBackwardImpl(act, y, ldy, dy, lddy, n, out);
}
void AttnFwd(int64_t n, const int32_t* segq, const int32_t* segk, const int32_t* at,
             const float* q, const float* k, const float* v, int d, float scale, float* alpha,
             float* e) {
  AttentionForwardImpl(n, segq, segk, at, q, k, v, d, scale, alpha, e);
}
void AttnBwd(int64_t n, const int32_t* segq, const int32_t* segk, const int32_t* at,
             const float* q, const float* k, const float* v, const float* alpha, const float* de,
             int d, float scale, float* dq, float* dk, float* dv) {
  AttentionBackwardImpl(n, segq, segk, at, q, k, v, alpha, de, d, scale, dq, dk, dv);
}
void SegMean(const float* x, const int32_t* seg, int64_t n, int d, float* dst, int64_t ld) {
  SegmentMeanImpl(x, seg, n, d, dst, ld);
}
void SegMeanGrad(const float* g, int64_t ldg, const int32_t* seg, int64_t n, int d, float* dx) {
  SegmentMeanGradImpl(g, ldg, seg, n, d, dx);
}
void TanhAll(float* x, int64_t n) { TanhInPlaceImpl(x, n); }
void ExpAll(float* x, int64_t n) { ExpInPlaceImpl(x, n); }

constexpr Table kTable = {Forward, InputGrad,   ParamGrad, ActBackward, AttnFwd,
                          AttnBwd, SegMean, SegMeanGrad, TanhAll,     ExpAll};
