#include "counterswarm/control/attitude_controller.h"

#include <cmath>

#include "counterswarm/math/rotations.h"

namespace counterswarm::control {

void AttitudeControllerParams::Validate() const {
  ThrowUnless(p.allFinite() && (p.array() >= 0).all() && (p.array() <= 100).all(),
              "control.attitude.p entries must be in [0, 100], got [{}, {}, {}]", p.x(), p.y(),
              p.z());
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

Eigen::Vector3d AttitudeControllerStepHeading(const AttitudeControllerParams& params, double roll_rad,
                                              double pitch_rad, const Eigen::Vector2d& heading_W,
                                              const Eigen::Quaterniond& q_WB) {
  const double t = params.max_tilt_rad;
  roll_rad = roll_rad < -t ? -t : (roll_rad > t ? t : roll_rad);
  pitch_rad = pitch_rad < -t ? -t : (pitch_rad > t ? t : pitch_rad);
  // Half-angle of the heading from its cosine and sine: no atan2.
  const double c = heading_W.x(), s = heading_W.y();
  Eigen::Quaterniond q_yaw;
  if (c > -0.999999) {
    const double ch = std::sqrt(0.5 * (1.0 + c));
    q_yaw = Eigen::Quaterniond(ch, 0, 0, s / (2.0 * ch));
  } else {
    q_yaw = math::QuatFromYaw(std::atan2(s, c));
  }
  return AttitudeControllerStepYawQuat(params, roll_rad, pitch_rad, q_yaw, q_WB);
}

Eigen::Vector3d AttitudeControllerStepYawQuat(const AttitudeControllerParams& params, double roll_rad,
                                              double pitch_rad, const Eigen::Quaterniond& q_yaw,
                                              const Eigen::Quaterniond& q_WB) {
  const double t = params.max_tilt_rad;
  roll_rad = roll_rad < -t ? -t : (roll_rad > t ? t : roll_rad);
  pitch_rad = pitch_rad < -t ? -t : (pitch_rad > t ? t : pitch_rad);
  // q_des = q_yaw * q_pitch * q_roll (intrinsic Z-Y-X), with the tilt part written out.
  double sr, cr, sp, cp;
  math::SinCos(0.5 * roll_rad, &sr, &cr);
  math::SinCos(0.5 * pitch_rad, &sp, &cp);
  const Eigen::Quaterniond q_tilt(cr * cp, sr * cp, cr * sp, -sr * sp);
  return params.p.cwiseProduct(math::RotationError(q_WB, q_yaw * q_tilt));
}

}  // namespace counterswarm::control
