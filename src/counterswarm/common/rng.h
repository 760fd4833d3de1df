// Explicit, seeded random numbers. No global RNG anywhere in the library (DESIGN.md §3).
//
// xoshiro256++ (Blackman & Vigna) seeded through splitmix64, plus distributions written
// out here, because std::uniform_real_distribution / std::normal_distribution differ
// between standard libraries and would break bit-identical replays across platforms.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace counterswarm {

/// splitmix64 step: a good 64-bit mixer, used for seeding and for hashing.
inline uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Mixes `value` into `hash` (order-dependent). Used for world-state hashes.
inline uint64_t HashCombine(uint64_t hash, uint64_t value) {
  uint64_t s = hash ^ (value + 0x9E3779B97F4A7C15ull + (hash << 6) + (hash >> 2));
  return SplitMix64(&s);
}

/// A small, fast, reproducible PRNG. Copyable: a copy continues the same stream.
// 128-bit product for UniformInt (a GCC/Clang extension on 64-bit targets).
__extension__ typedef unsigned __int128 Uint128;

class Rng {
 public:
  /// Stream `stream` of seed `seed` (e.g. stream = env index): independent for practical use.
  explicit Rng(uint64_t seed = 0, uint64_t stream = 0) { Seed(seed, stream); }

  void Seed(uint64_t seed, uint64_t stream = 0) {
    uint64_t sm = seed ^ (stream * 0xD1B54A32D192ED03ull);
    for (auto& word : s_) word = SplitMix64(&sm);
  }

  /// Uniform 64-bit integer.
  uint64_t NextU64() {
    const uint64_t result = Rotl(s_[0] + s_[3], 23) + s_[0];
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  /// Uniform double in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  /// Uniform double in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Uniform integer in [0, n); n > 0. Lemire's multiply-shift (negligible bias for n << 2^64).
  uint64_t UniformInt(uint64_t n) {
    return static_cast<uint64_t>((static_cast<Uint128>(NextU64()) * n) >> 64);
  }
  /// True with probability p.
  bool Bernoulli(double p) { return Uniform() < p; }
  /// Standard normal via Box–Muller (one value per call; deterministic, no cached state).
  double Normal() {
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  /// Hash of the internal state (for state hashes and tests).
  uint64_t StateHash() const {
    uint64_t h = 0;
    for (auto w : s_) h = HashCombine(h, w);
    return h;
  }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace counterswarm
