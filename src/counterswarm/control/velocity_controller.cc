#include "counterswarm/control/velocity_controller.h"

#include <algorithm>
#include <cmath>
#include <utility>


namespace counterswarm::control {

void VelocityControllerParams::Validate() const {
  const std::pair<const char*, double> gains[] = {
      {"xy_p", xy_p}, {"xy_i", xy_i}, {"z_p", z_p}, {"z_i", z_i}, {"max_integral", max_integral}};
  for (const auto& [key, g] : gains) {
    ThrowUnless(std::isfinite(g) && g >= 0 && g <= 100,
                "control.velocity.{} must be in [0, 100], got {}", key, g);
  }
  ThrowUnless(min_throttle >= 0 && min_throttle < max_throttle && max_throttle <= 1,
              "control.velocity needs 0 <= min_throttle < max_throttle <= 1, got {} and {}",
              min_throttle, max_throttle);
}

TiltThrottle VelocityControllerStep(const VelocityControllerParams& params,
                                    VelocityControllerState* state, const Eigen::Vector3d& v_cmd_W,
                                    const Eigen::Vector3d& v_WB, const Eigen::Vector2d& heading_W,
                                    double hover_signal, double max_tilt_rad, double dt) {
  const Eigen::Vector3d e = v_cmd_W - v_WB;
  const double c = heading_W.x(), s = heading_W.y();
  const Eigen::Vector2d e_h(c * e.x() + s * e.y(), -s * e.x() + c * e.y());  // (forward, left)
  state->integral_xy = (state->integral_xy + dt * params.xy_i * e_h)
                           .cwiseMax(-params.max_integral)
                           .cwiseMin(params.max_integral);
  const Eigen::Vector2d a = params.xy_p * e_h + state->integral_xy;
  TiltThrottle out;
  out.pitch_rad = a.x();   // nose down accelerates forward
  out.roll_rad = -a.y();   // right side down accelerates right, so left needs negative roll
  const double tilt2 = out.roll_rad * out.roll_rad + out.pitch_rad * out.pitch_rad;
  if (tilt2 > max_tilt_rad * max_tilt_rad) {
    const double tilt = std::sqrt(tilt2);
    out.roll_rad *= max_tilt_rad / tilt;
    out.pitch_rad *= max_tilt_rad / tilt;
  }

  double ff = 0;
  if (params.hover_feedforward) {
    // cos(roll) cos(pitch) to 4th order (error < 5e-5 at the 0.57 rad tilt cap): enough
    // for a feed-forward the PI loop trims anyway.
    const double r2 = out.roll_rad * out.roll_rad, p2 = out.pitch_rad * out.pitch_rad;
    const double cr = 1 - r2 * (0.5 - r2 * (1.0 / 24)), cp = 1 - p2 * (0.5 - p2 * (1.0 / 24));
    const double cz = std::max(0.5, cr * cp);
    ff = hover_signal / cz;
  }
  const double unclamped = ff + params.z_p * e.z() + state->integral_z;
  // Conditional integration: do not wind up against a saturated throttle.
  const bool push_up = e.z() > 0;
  if (!(unclamped >= params.max_throttle && push_up) && !(unclamped <= params.min_throttle && !push_up)) {
    state->integral_z = std::clamp(state->integral_z + dt * params.z_i * e.z(), -params.max_integral,
                                   params.max_integral);
  }
  out.throttle = std::clamp(ff + params.z_p * e.z() + state->integral_z, params.min_throttle,
                            params.max_throttle);
  return out;
}

}  // namespace counterswarm::control
