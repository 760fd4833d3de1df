// Aerodynamics: per-face drag as AirSim computes it, and the standard-atmosphere air density.
//
// Drag (docs/physics.md, "Drag"). AirSim (AirLib/include/vehicles/multirotor/
// MultiRotorPhysicsBody.hpp, createDragVertices; AirLib/include/physics/FastPhysicsEngine.hpp,
// getDragWrench) models the airframe as drag faces: a face with outward normal n at r_B sees
// the vertex velocity u = v_air_B + w_B x r_B; when n.u > kDragMinVelocity (0.1 m/s) it
// gets the force F = -n 1/2 rho Cd A (n.u)^2 and the torque r_B x F. AirSim's six faces lie
// on the body axes (normal +-x at (+-box_x, 0, 0), ...), so n.(w x r) = 0 and r x F = 0:
// they give the per-axis drag F_i = -1/2 rho Cd A_i |v_i| v_i (for |v_i| > 0.1 m/s) and
// exactly no angular drag. That is what the central faces (drag_area_B) compute here, in
// closed form. DragModel::kRotorDiscs adds faces at every rotor hub (disc area on +-z, the
// edge-on disc D h on +-x, +-y), evaluated with the same vertex formula; through w x r_hub
// they damp roll, pitch and yaw. The loop over hubs is fixed-size; no allocation, no libm.
//
// Density: AirSim scales rotor thrust and torque by rho(h) / rho(0) (RotorActuator.hpp,
// air_density_ratio_) and evaluates drag with rho(h) (Environment.hpp -> EarthUtils.hpp,
// standard atmosphere). AirDensityRatio is that ratio for the troposphere.
#pragma once

#include <Eigen/Core>

#include "counterswarm/physics/quadrotor.h"

namespace counterswarm::physics {

/// Drag force (N) and torque (N·m), body frame, for air density rho (kg/m³), air-relative
/// velocity v_air_B (m/s) and body rates w_B (rad/s).
inline void DragWrench(const QuadrotorParams& params, double rho, const Eigen::Vector3d& v_air_B,
                       const Eigen::Vector3d& w_B, Eigen::Vector3d* F_B, Eigen::Vector3d* tau_B) {
  const double k = 0.5 * rho * params.linear_drag_coefficient;
  const double vmin = params.drag_min_speed_mps;
  // Central face pairs: only the face moving into the air (n.v > vmin) is loaded.
  const Eigen::Array3d speed = v_air_B.array().abs();
  *F_B = (speed > vmin).select(-k * params.drag_area_B.array() * speed * v_air_B.array(), 0.0).matrix();
  tau_B->setZero();
  if (params.drag_model != DragModel::kRotorDiscs) return;
  const double kxy = k * params.rotor_face_area_xy, kz = k * params.rotor_face_area_z;
  for (int j = 0; j < kNumRotors; ++j) {
    const Eigen::Vector3d& r = params.rotors[j].p_BR;
    const Eigen::Vector3d u = v_air_B + w_B.cross(r);
    Eigen::Vector3d f;
    for (int i = 0; i < 3; ++i) {
      const double s = u[i], a = s < 0 ? -s : s;
      f[i] = a > vmin ? -(i == 2 ? kz : kxy) * a * s : 0.0;
    }
    *F_B += f;
    *tau_B += r.cross(f);
  }
}

/// Air density at altitude h over the density at sea level, rho(h) / rho(0), of AirSim's
/// standard atmosphere (EarthUtils.hpp: geopotential height h' = R h / (R + h),
/// T = 288.15 - 6.5 h'[km], p = 101325 (288.15 / T)^-5.255877, rho = p / (287.053 T)), so
/// (T / 288.15)^4.255877. Troposphere only: h is clamped to [-2000, 11000] m. A series, no
/// libm call (|error| < 1e-7 over the range).
inline double AirDensityRatio(double altitude_m) {
  const double h = altitude_m < -2000.0 ? -2000.0 : (altitude_m > 11000.0 ? 11000.0 : altitude_m);
  const double e = h * (1.0 / 6378137.0);
  const double hg = h * (1.0 - e * (1.0 - e));  // R h / (R + h) = h / (1 + e), to e^3
  const double x = (6.5e-3 / 288.15) * hg;      // 1 - T / 288.15
  // (1 - x)^0.255877 = sum c_k x^k, c_k = c_(k-1) (k - 1 - a) / k, a = 0.255877; Estrin's
  // scheme (short dependency chains: this runs every substep).
  constexpr double a = 0.255877;
  constexpr double c1 = -a, c2 = c1 * (1 - a) / 2, c3 = c2 * (2 - a) / 3, c4 = c3 * (3 - a) / 4,
                   c5 = c4 * (4 - a) / 5, c6 = c5 * (5 - a) / 6, c7 = c6 * (6 - a) / 7,
                   c8 = c7 * (7 - a) / 8, c9 = c8 * (8 - a) / 9;
  const double x2 = x * x, x4 = x2 * x2;
  const double q0 = (1 + c1 * x) + (c2 + c3 * x) * x2, q1 = (c4 + c5 * x) + (c6 + c7 * x) * x2;
  const double frac = q0 + (q1 + (c8 + c9 * x) * x4) * x4;
  const double y = 1.0 - x, y2 = y * y;
  return y2 * y2 * frac;
}

/// Terminal speed (m/s) of a level body falling along -z in still air of density rho
/// (default: the airframe's sea-level density).
double TerminalSpeed(const QuadrotorParams& params, double rho = 0.0);

/// Steady level-flight speed (m/s) along body x at pitch `tilt_rad` (nose down), thrust
/// chosen to hold altitude, still air of density rho (0: the airframe's): the speed where
/// the thrust's horizontal part balances DragWrench. Bisection; not for hot loops.
double LevelFlightSpeedAtTilt(const QuadrotorParams& params, double tilt_rad, double rho = 0.0);

}  // namespace counterswarm::physics
