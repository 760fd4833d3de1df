#include "counterswarm/physics/aero.h"

#include <cmath>
#include <limits>

namespace counterswarm::physics {

double TerminalSpeed(const QuadrotorParams& params) {
  const double k = 0.5 * params.air_density * params.linear_drag_coefficient * params.drag_area_B.z();
  if (k <= 0) return std::numeric_limits<double>::infinity();
  return std::sqrt(params.mass_kg * params.gravity / k);
}

}  // namespace counterswarm::physics
