// Angle-level stage: P on the attitude error -> body-rate commands. The error is the
// rotation vector from the current to the desired attitude (math::RotationError), which is
// the Euler-angle error of SimpleFlight for small angles and stays well defined for large
// ones. Commanded tilt is capped at max_tilt_rad.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "counterswarm/common/check.h"
#include "counterswarm/math/eigen_config.h"

namespace counterswarm::control {

/// Gains of the angle stage (config section [control.attitude]).
struct AttitudeControllerParams {
  // (rad/s) per rad, roll / pitch / yaw. AirSim uses 2.5 on all three; roll/pitch 5.0 cut
  // the 5 m/s velocity-step overshoot from 10 % to 1 % (docs/control.md).
  Eigen::Vector3d p{5.0, 5.0, 2.5};
  double max_tilt_rad = 0.5707;      // rad (32.7°), cap on commanded roll and pitch

  template <class V>
  void Visit(V& v) {
    math::VisitVector3(v, "p", p);
    v("max_tilt_rad", max_tilt_rad);
  }
  void Validate() const;
};

/// Body rates (rad/s) that turn q_WB toward the attitude given by roll, pitch (both clamped
/// to max_tilt_rad) and yaw (rad).
Eigen::Vector3d AttitudeControllerStep(const AttitudeControllerParams& params, double roll_rad,
                                       double pitch_rad, double yaw_rad,
                                       const Eigen::Quaterniond& q_WB);

/// As AttitudeControllerStep, with the desired heading given as the yaw quaternion
/// q_yaw = math::QuatFromYaw(yaw) (callers with a fixed heading compute it once).
Eigen::Vector3d AttitudeControllerStepYawQuat(const AttitudeControllerParams& params, double roll_rad,
                                              double pitch_rad, const Eigen::Quaterniond& q_yaw,
                                              const Eigen::Quaterniond& q_WB);

/// As AttitudeControllerStep, with the desired heading given as the unit vector
/// (cos yaw, sin yaw) instead of an angle.
Eigen::Vector3d AttitudeControllerStepHeading(const AttitudeControllerParams& params, double roll_rad,
                                              double pitch_rad, const Eigen::Vector2d& heading_W,
                                              const Eigen::Quaterniond& q_WB);

}  // namespace counterswarm::control
