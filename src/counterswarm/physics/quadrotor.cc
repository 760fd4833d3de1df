#include "counterswarm/physics/quadrotor.h"

#include <cmath>
#include <cstring>

#include "counterswarm/common/rng.h"

namespace counterswarm::physics {

double ThrustToWeight(const QuadrotorParams& params) {
  double total = 0;
  for (const Rotor& r : params.rotors) total += r.max_thrust_n;
  return total / (params.mass_kg * params.gravity);
}

double HoverSignal(const QuadrotorParams& params, double density_ratio) {
  const double tw = ThrustToWeight(params) * density_ratio;
  if (tw <= 0) return 1.0;
  const double f = 1.0 / tw;  // thrust fraction each rotor must give
  return params.thrust_model == ThrustModel::kLinear ? f : std::sqrt(f);
}

namespace {
uint64_t Bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
}  // namespace

uint64_t StateHash(const QuadrotorState& s) {
  uint64_t h = 0x51ed270b27a4b3c5ull;
  for (int i = 0; i < 3; ++i) h = HashCombine(h, Bits(s.p_WB[i]));
  for (int i = 0; i < 3; ++i) h = HashCombine(h, Bits(s.v_WB[i]));
  for (int i = 0; i < 4; ++i) h = HashCombine(h, Bits(s.q_WB.coeffs()[i]));
  for (int i = 0; i < 3; ++i) h = HashCombine(h, Bits(s.w_WB_B[i]));
  for (double m : s.motor) h = HashCombine(h, Bits(m));
  h = HashCombine(h, (s.landed ? 1u : 0u) | (s.crashed ? 2u : 0u) | (s.invalid ? 4u : 0u));
  h = HashCombine(h, Bits(s.time_s));
  return h;
}

}  // namespace counterswarm::physics
