#include "counterswarm/physics/aero.h"

#include <cmath>
#include <limits>

namespace counterswarm::physics {

double TerminalSpeed(const QuadrotorParams& params, double rho) {
  if (rho <= 0) rho = params.air_density;
  const double k = 0.5 * rho * params.linear_drag_coefficient *
                   (params.drag_area_B.z() + (params.drag_model == DragModel::kRotorDiscs
                                                  ? kNumRotors * params.rotor_face_area_z
                                                  : 0.0));
  if (k <= 0) return std::numeric_limits<double>::infinity();
  const double v = std::sqrt(params.mass_kg * params.gravity / k);
  return v > params.drag_min_speed_mps ? v : params.drag_min_speed_mps;
}

double LevelFlightSpeedAtTilt(const QuadrotorParams& params, double tilt_rad, double rho) {
  if (rho <= 0) rho = params.air_density;
  const double c = std::cos(tilt_rad), s = std::sin(tilt_rad);
  // Pitch nose down by tilt: x_B = (c, 0, -s), z_B = (s, 0, c) in W; flying along +x_W.
  auto net_forward = [&](double v) {
    const Eigen::Vector3d v_B(c * v, 0.0, s * v);
    Eigen::Vector3d F, tau;
    DragWrench(params, rho, v_B, Eigen::Vector3d::Zero(), &F, &tau);
    const double drag_x = F.x() * c + F.z() * s, drag_z = -F.x() * s + F.z() * c;
    const double thrust = (params.mass_kg * params.gravity - drag_z) / c;  // holds altitude
    return thrust * s + drag_x;
  };
  double lo = 0.0, hi = 300.0;
  if (net_forward(hi) > 0) return std::numeric_limits<double>::infinity();
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (net_forward(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace counterswarm::physics
