#include "counterswarm/eval/wilson_interval.h"

#include <algorithm>
#include <cmath>

namespace counterswarm::eval {

std::pair<double, double> WilsonInterval(double successes, double trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double p = successes / trials, z2 = z * z;
  const double denom = 1.0 + z2 / trials;
  const double centre = (p + z2 / (2.0 * trials)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / trials + z2 / (4.0 * trials * trials)) / denom;
  // At 0 % and 100 % the bound is exactly 0 (1); rounding must not move it inside.
  const double low = successes <= 0 ? 0.0 : std::max(0.0, centre - half);
  const double high = successes >= trials ? 1.0 : std::min(1.0, centre + half);
  return {low, high};
}

}  // namespace counterswarm::eval
