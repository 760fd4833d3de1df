// Body-rate stage: PID on the body rates (FLU, rad/s) -> normalised torque commands that
// the mixer adds to the collective throttle (units: motor signal, 0..1 per rotor).
#pragma once

#include <Eigen/Core>

#include "counterswarm/common/check.h"
#include "counterswarm/math/eigen_config.h"

namespace counterswarm::control {

/// Gains of the rate stage (config section [control.rate]).
struct RateControllerParams {
  Eigen::Vector3d p{0.25, 0.25, 0.25};  // signal per rad/s (AirSim SimpleFlight: 0.25)
  Eigen::Vector3d i{0.0, 0.0, 0.0};     // signal per rad (integral of rate error)
  Eigen::Vector3d d{0.0, 0.0, 0.0};     // signal per rad/s² (derivative on measurement)
  double max_rate_radps = 2.5;          // rad/s, cap on commanded rates (AirSim: 2.5)
  double max_output = 0.5;              // signal, cap on each axis output
  double max_integral = 0.2;            // signal, cap on each axis integral contribution

  template <class V>
  void Visit(V& v) {
    math::VisitVector3(v, "p", p);
    math::VisitVector3(v, "i", i);
    math::VisitVector3(v, "d", d);
    v("max_rate_radps", max_rate_radps);
    v("max_output", max_output);
    v("max_integral", max_integral);
  }
  void Validate() const;
};

/// Integrator and previous measurement of the rate stage.
struct RateControllerState {
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();  // signal, integral contribution
  Eigen::Vector3d last_w_B = Eigen::Vector3d::Zero();  // rad/s, for the D term
  bool has_last = false;
};

/// Normalised (roll, pitch, yaw) torque command that drives w_B toward rates_cmd_B
/// (clamped to max_rate_radps). dt in s.
Eigen::Vector3d RateControllerStep(const RateControllerParams& params, RateControllerState* state,
                                   const Eigen::Vector3d& rates_cmd_B, const Eigen::Vector3d& w_B,
                                   double dt);

}  // namespace counterswarm::control
