// Interception of a constant-velocity target by a pursuer of bounded speed.
#pragma once

namespace counterswarm::baselines {

/// Result of SolveIntercept.
struct Intercept {
  bool feasible = false;  // a finite interception time exists
  double t_s = 0.0;       // earliest time at which the pursuer can be where the target is, s
  double x = 0.0, y = 0.0;  // interception point, m
};

/// Earliest t >= 0 with |p_T + v_T t − p_P| = speed · t: the pursuer at (px, py) flying
/// straight at `speed` (m/s, > 0) meets a target at (tx, ty) moving with (tvx, tvy) m/s.
/// Infeasible when the target is as fast or faster and moving away.
Intercept SolveIntercept(double px, double py, double speed, double tx, double ty, double tvx,
                         double tvy);

}  // namespace counterswarm::baselines
