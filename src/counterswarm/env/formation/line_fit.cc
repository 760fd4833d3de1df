#include "counterswarm/env/formation/line_fit.h"

#include <cmath>
#include <limits>

namespace counterswarm::env::formation {

namespace {
// Relative threshold under which a spread counts as zero (degenerate fit).
constexpr double kDegenerate = 1e-12;
}  // namespace

bool FootFromOrigin(const LineSums& s, FitKind kind, Vec2* foot) {
  if (s.n < 2) return false;
  const double mx = s.sx / s.n, my = s.sy / s.n;
  const double cxx = s.sxx - s.sx * mx, cxy = s.sxy - s.sx * my, cyy = s.syy - s.sy * my;
  const double scale = s.sxx + s.syy + 1e-300;
  if (kind == FitKind::kOls) {
    if (!(cxx > kDegenerate * scale)) return false;
    const double m = cxy / cxx, c = my - m * mx;
    // Foot of (0, 0) on y = m x + c.
    const double inv = 1.0 / (1.0 + m * m);
    *foot = Vec2(-m * c * inv, c * inv);
    return std::isfinite(foot->x()) && std::isfinite(foot->y());
  }
  // TLS: line through the centroid along the principal axis of the scatter matrix.
  if (!(cxx + cyy > kDegenerate * scale)) return false;
  const double angle = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
  const Vec2 u(std::cos(angle), std::sin(angle));
  const Vec2 centroid(mx, my);
  *foot = centroid - u * u.dot(centroid);
  return true;
}

GlobalResiduals ComputeResiduals(std::span<const Vec2> p) {
  GlobalResiduals r;
  const double n = static_cast<double>(p.size());
  if (p.size() < 2) return r;
  double mx = 0, my = 0;
  for (const auto& q : p) {
    mx += q.x();
    my += q.y();
  }
  mx /= n;
  my /= n;
  double cxx = 0, cxy = 0, cyy = 0;
  for (const auto& q : p) {
    const double dx = q.x() - mx, dy = q.y() - my;
    cxx += dx * dx;
    cxy += dx * dy;
    cyy += dy * dy;
  }
  // OLS vertical residual: Syy - Sxy^2 / Sxx (centred sums).
  r.ols_vertical = cxx > 0 ? std::max(0.0, cyy - cxy * cxy / cxx)
                           : (cyy > 0 ? std::numeric_limits<double>::infinity() : 0.0);
  // Orthogonal residual: the smaller eigenvalue of the centred scatter matrix.
  const double half_tr = 0.5 * (cxx + cyy);
  const double disc = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  r.orthogonal = std::max(0.0, half_tr - disc);
  return r;
}

}  // namespace counterswarm::env::formation
