// Position stage: P on the position error -> world velocity command, its norm capped at
// the smaller of max_speed_mps and the command's speed limit.
#pragma once

#include <Eigen/Core>

#include "counterswarm/common/check.h"

namespace counterswarm::control {

/// Gains of the position stage (config section [control.position]).
struct PositionControllerParams {
  // (m/s) per m. AirSim uses 0.25 (a 4 s time constant: take-off to 3 m took 13.7 s);
  // 1.0 reaches the goal 2-3x sooner without overshoot (docs/control.md).
  double xy_p = 1.0;           // (m/s) per m, horizontal
  double z_p = 1.0;            // (m/s) per m, vertical
  double max_speed_mps = 6.0;  // m/s, cap on the commanded speed (AirSim: 6)

  template <class V>
  void Visit(V& v) {
    v("xy_p", xy_p);
    v("z_p", z_p);
    v("max_speed_mps", max_speed_mps);
  }
  void Validate() const;
};

/// Velocity command (m/s, ENU) toward p_goal_W; speed_limit_mps <= 0 means max_speed_mps.
Eigen::Vector3d PositionControllerStep(const PositionControllerParams& params,
                                       const Eigen::Vector3d& p_goal_W,
                                       const Eigen::Vector3d& p_WB, double speed_limit_mps);

}  // namespace counterswarm::control
