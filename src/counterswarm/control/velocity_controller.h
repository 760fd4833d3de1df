// Velocity stage: world velocity error -> (roll, pitch) tilt commands and collective
// throttle. Horizontal: P(I) on the velocity error rotated into the heading frame gives
// pitch (forward) and roll (left = negative roll); vertical: PI on the z velocity error
// plus the hover throttle feed-forward divided by the tilt cosine.
#pragma once

#include <Eigen/Core>

#include "counterswarm/common/check.h"

namespace counterswarm::control {

/// Gains of the velocity stage (config section [control.velocity]).
struct VelocityControllerParams {
  double xy_p = 0.2;        // rad of tilt per m/s of horizontal velocity error (AirSim: 0.2)
  double xy_i = 0.0;        // rad per m of integrated horizontal error
  double z_p = 2.0;         // throttle per m/s of vertical velocity error (AirSim: 2)
  double z_i = 2.0;         // throttle per m of integrated vertical error (AirSim: 2)
  double max_integral = 0.3;  // cap on each integral contribution (rad / throttle)
  double min_throttle = 0.05; // throttle floor in flight (keeps attitude authority)
  double max_throttle = 0.95; // throttle ceiling (leaves room for torque)
  bool hover_feedforward = true;  // add the hover throttle / cos(tilt) to the z loop

  template <class V>
  void Visit(V& v) {
    v("xy_p", xy_p);
    v("xy_i", xy_i);
    v("z_p", z_p);
    v("z_i", z_i);
    v("max_integral", max_integral);
    v("min_throttle", min_throttle);
    v("max_throttle", max_throttle);
    v("hover_feedforward", hover_feedforward);
  }
  void Validate() const;
};

/// Integrators of the velocity stage.
struct VelocityControllerState {
  Eigen::Vector2d integral_xy = Eigen::Vector2d::Zero();  // rad, heading-frame (fwd, left)
  double integral_z = 0.0;                                // throttle
};

/// Output of the velocity stage: attitude set-point (roll, pitch) and throttle.
struct TiltThrottle {
  double roll_rad = 0;
  double pitch_rad = 0;
  double throttle = 0;
};

/// Tilt and throttle that drive v_WB toward v_cmd_W. heading_W is the unit vector
/// (cos yaw, sin yaw) of the current heading (math::HeadingOf), hover_signal the
/// airframe's (physics::HoverSignal), max_tilt_rad the attitude cap.
TiltThrottle VelocityControllerStep(const VelocityControllerParams& params,
                                    VelocityControllerState* state, const Eigen::Vector3d& v_cmd_W,
                                    const Eigen::Vector3d& v_WB, const Eigen::Vector2d& heading_W,
                                    double hover_signal, double max_tilt_rad, double dt);

}  // namespace counterswarm::control
