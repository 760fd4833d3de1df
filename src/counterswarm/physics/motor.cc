#include "counterswarm/physics/motor.h"

#include <cmath>

namespace counterswarm::physics {

int SanitizeMotorCommand(MotorCommand* cmd) {
  int bad = 0;
  for (double& u : cmd->u) {
    if (!std::isfinite(u)) {
      u = 0.0;
      ++bad;
    } else {
      u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    }
  }
  return bad;
}

double RotorRpm(const QuadrotorParams& params, int i, double m) {
  const double max_rpm = params.rotors[i].max_rpm;
  m = m < 0 ? 0 : m;
  return params.thrust_model == ThrustModel::kLinear ? std::sqrt(m) * max_rpm : m * max_rpm;
}

}  // namespace counterswarm::physics
