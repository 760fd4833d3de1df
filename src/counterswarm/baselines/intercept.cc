#include "counterswarm/baselines/intercept.h"

#include <cmath>

namespace counterswarm::baselines {

Intercept SolveIntercept(double px, double py, double speed, double tx, double ty, double tvx,
                         double tvy) {
  // |d + v t| = s t with d = p_T − p_P:  (v·v − s²) t² + 2 (d·v) t + d·d = 0.
  const double dx = tx - px, dy = ty - py;
  const double a = tvx * tvx + tvy * tvy - speed * speed;
  const double b = 2.0 * (dx * tvx + dy * tvy);
  const double c = dx * dx + dy * dy;
  Intercept out;
  double t = -1.0;
  if (c == 0.0) {
    t = 0.0;
  } else if (std::abs(a) < 1e-12 * (speed * speed + 1e-300)) {
    // Equal speeds: linear equation b t + c = 0.
    if (b < 0.0) t = -c / b;
  } else {
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      // Numerically stable roots.
      const double q = -0.5 * (b + (b >= 0 ? sq : -sq));
      const double r1 = q / a;
      const double r2 = (q != 0.0) ? c / q : -1.0;
      const double lo = std::min(r1, r2), hi = std::max(r1, r2);
      t = lo >= 0.0 ? lo : (hi >= 0.0 ? hi : -1.0);
    }
  }
  if (t >= 0.0 && std::isfinite(t)) {
    out.feasible = true;
    out.t_s = t;
    out.x = tx + tvx * t;
    out.y = ty + tvy * t;
  }
  return out;
}

}  // namespace counterswarm::baselines
