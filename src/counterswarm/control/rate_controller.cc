#include "counterswarm/control/rate_controller.h"

#include <cmath>

namespace counterswarm::control {

void RateControllerParams::Validate() const {
  ThrowUnless(p.allFinite() && (p.array() >= 0).all(), "control.rate.p must be >= 0");
  ThrowUnless(i.allFinite() && (i.array() >= 0).all(), "control.rate.i must be >= 0");
  ThrowUnless(d.allFinite() && (d.array() >= 0).all(), "control.rate.d must be >= 0");
  ThrowUnless(std::isfinite(max_rate_radps) && max_rate_radps > 0,
              "control.rate.max_rate_radps must be > 0 rad/s, got {}", max_rate_radps);
  ThrowUnless(std::isfinite(max_output) && max_output > 0 && max_output <= 1,
              "control.rate.max_output must be in (0, 1], got {}", max_output);
  ThrowUnless(std::isfinite(max_integral) && max_integral >= 0,
              "control.rate.max_integral must be >= 0, got {}", max_integral);
}

Eigen::Vector3d RateControllerStep(const RateControllerParams& params, RateControllerState* state,
                                   const Eigen::Vector3d& rates_cmd_B, const Eigen::Vector3d& w_B,
                                   double dt) {
  const Eigen::Vector3d cmd =
      rates_cmd_B.cwiseMax(-params.max_rate_radps).cwiseMin(params.max_rate_radps);
  const Eigen::Vector3d e = cmd - w_B;
  state->integral = (state->integral + dt * params.i.cwiseProduct(e))
                        .cwiseMax(-params.max_integral)
                        .cwiseMin(params.max_integral);
  Eigen::Vector3d out = params.p.cwiseProduct(e) + state->integral;
  if (state->has_last && dt > 0) out -= params.d.cwiseProduct(w_B - state->last_w_B) / dt;
  state->last_w_B = w_B;
  state->has_last = true;
  return out.cwiseMax(-params.max_output).cwiseMin(params.max_output);
}

}  // namespace counterswarm::control
