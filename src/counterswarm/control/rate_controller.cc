#include "counterswarm/control/rate_controller.h"

#include <cmath>

namespace counterswarm::control {

void RateControllerParams::Validate() const {
  // Gains far above the defaults (0.25, 0, 0) only saturate the mixer or blow up the state:
  // each entry must lie in [0, 10] (docs/control.md).
  auto check = [](const char* key, const Eigen::Vector3d& g) {
    ThrowUnless(g.allFinite() && (g.array() >= 0).all() && (g.array() <= 10).all(),
                "control.rate.{} entries must be in [0, 10], got [{}, {}, {}]", key, g.x(), g.y(),
                g.z());
  };
  check("p", p);
  check("i", i);
  check("d", d);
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
