// Line fits for the formation task: ordinary least squares y = m x + c (the case study's
// fit; singular for vertical point sets) and total least squares (principal axis; no
// singularity for vertical lines or m = 0), plus the foot of the perpendicular from a
// point to the fitted line and the two global residuals the benchmark reports.
#pragma once

#include <span>

#include "counterswarm/comms/link_set.h"

namespace counterswarm::env::formation {

using comms::Vec2;

/// Which fit an agent uses.
enum class FitKind { kOls, kTls };

/// Running sums of points relative to an origin chosen by the caller (for accuracy: the
/// agent's own position, so the sums stay small).
struct LineSums {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  void Add(double x, double y) {
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
  }
};

/// Foot of the perpendicular from the origin of the sums' frame to the fitted line.
/// Returns false when the fit is undefined: fewer than 2 points; OLS with (near-)zero
/// spread in x (a vertical set: y = m x + c has no solution); TLS with all points equal.
bool FootFromOrigin(const LineSums& s, FitKind kind, Vec2* foot);

/// Residuals of one global fit through all points.
struct GlobalResiduals {
  double ols_vertical = 0;  // sum of squared vertical residuals of the OLS line y = m x + c, m^2
  double orthogonal = 0;    // sum of squared perpendicular distances to the TLS line, m^2
};
/// Two-pass (centred) computation; ols_vertical is +inf for a vertical point set.
GlobalResiduals ComputeResiduals(std::span<const Vec2> p);

}  // namespace counterswarm::env::formation
