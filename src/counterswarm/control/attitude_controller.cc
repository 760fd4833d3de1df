#include "counterswarm/control/attitude_controller.h"

#include <cmath>

#include "counterswarm/math/rotations.h"

namespace counterswarm::control {

void AttitudeControllerParams::Validate() const {
  ThrowUnless(p.allFinite() && (p.array() >= 0).all(), "control.attitude.p must be >= 0");
  ThrowUnless(std::isfinite(max_tilt_rad) && max_tilt_rad > 0 && max_tilt_rad < 1.5,
              "control.attitude.max_tilt_rad must be in (0, 1.5) rad, got {}", max_tilt_rad);
}

Eigen::Vector3d AttitudeControllerStep(const AttitudeControllerParams& params, double roll_rad,
                                       double pitch_rad, double yaw_rad,
                                       const Eigen::Quaterniond& q_WB) {
  const double t = params.max_tilt_rad;
  roll_rad = roll_rad < -t ? -t : (roll_rad > t ? t : roll_rad);
  pitch_rad = pitch_rad < -t ? -t : (pitch_rad > t ? t : pitch_rad);
  const Eigen::Quaterniond q_des = math::QuatFromEuler(roll_rad, pitch_rad, yaw_rad);
  return params.p.cwiseProduct(math::RotationError(q_WB, q_des));
}

}  // namespace counterswarm::control
