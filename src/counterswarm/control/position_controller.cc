#include "counterswarm/control/position_controller.h"

#include <cmath>

namespace counterswarm::control {

void PositionControllerParams::Validate() const {
  ThrowUnless(std::isfinite(xy_p) && xy_p > 0 && xy_p <= 100,
              "control.position.xy_p must be in (0, 100], got {}", xy_p);
  ThrowUnless(std::isfinite(z_p) && z_p > 0 && z_p <= 100,
              "control.position.z_p must be in (0, 100], got {}", z_p);
  ThrowUnless(std::isfinite(max_speed_mps) && max_speed_mps > 0,
              "control.position.max_speed_mps must be > 0 m/s, got {}", max_speed_mps);
}

Eigen::Vector3d PositionControllerStep(const PositionControllerParams& params,
                                       const Eigen::Vector3d& p_goal_W,
                                       const Eigen::Vector3d& p_WB, double speed_limit_mps) {
  const Eigen::Vector3d e = p_goal_W - p_WB;
  Eigen::Vector3d v(params.xy_p * e.x(), params.xy_p * e.y(), params.z_p * e.z());
  double cap = params.max_speed_mps;
  if (speed_limit_mps > 0 && speed_limit_mps < cap) cap = speed_limit_mps;
  const double n = v.norm();
  if (n > cap) v *= cap / n;
  return v;
}

}  // namespace counterswarm::control
