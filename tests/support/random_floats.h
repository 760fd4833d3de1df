// RandomFloats: n normally distributed floats (mean 0, standard deviation `scale`) from a
// fixed seed, for tests that feed kernels and networks arbitrary but reproducible inputs.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace counterswarm::testing {

inline std::vector<float> RandomFloats(size_t n, uint32_t seed, float scale = 1.f) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> d(0.f, scale);
  std::vector<float> v(n);
  for (auto& x : v) x = d(gen);
  return v;
}

}  // namespace counterswarm::testing
