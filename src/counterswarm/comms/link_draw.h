// Counter-based random draws for links.
//
// Every random decision about link i -> j in one round is a pure function of
// (round_key, i, j, salt): a 64-bit mix of those numbers, split into two independent
// 32-bit uniforms. Round keys come from the caller's seeded Rng (one NextU64() per round),
// so a run stays reproducible per seed, and -- the point of the design -- any way of
// enumerating candidate pairs (brute-force O(N^2), spatial hash, one receiver at a time)
// draws exactly the same numbers for the same pair. That makes the spatial-hash path
// testably identical to the O(N^2) path, and makes results independent of thread count and
// iteration order.
#pragma once

#include <cstdint>

namespace counterswarm::comms {

/// 64-bit finalizer (splitmix64 / Stafford variant 13).
inline uint64_t Mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// The 64 random bits of pair (a, b) in the round with key `round_key`; `salt` separates
/// independent uses (channel draw, bandwidth shuffle, ...).
inline uint64_t LinkBits(uint64_t round_key, uint32_t a, uint32_t b, uint32_t salt = 0) {
  uint64_t z = round_key + 0x9E3779B97F4A7C15ull * (1 + salt);
  z = Mix64(z ^ ((static_cast<uint64_t>(a) << 32) | b));
  return Mix64(z + 0xD1B54A32D192ED03ull);
}

/// First uniform of the bits, in (0, 1): (high 32 bits + 0.5) / 2^32.
inline double UniformHi(uint64_t bits) { return ((bits >> 32) + 0.5) * 0x1.0p-32; }
/// Second, independent uniform, in (0, 1), from the low 32 bits.
inline double UniformLo(uint64_t bits) { return ((bits & 0xFFFFFFFFull) + 0.5) * 0x1.0p-32; }

}  // namespace counterswarm::comms
