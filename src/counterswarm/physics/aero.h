// Aerodynamic drag of the airframe, an analytic equivalent of AirSim's per-face model.
//
// Linear drag acts on the air-relative velocity v_B = R^T (v_WB - wind_W), per body axis:
//   F_i = -1/2 rho Cd A_i |v_i| v_i,
// with A_i the area projected along axis i (body box faces, plus the rotor disks along z,
// as AirSim adds rotor drag faces). Angular drag is quadratic per body axis:
//   tau_i = -c_i |w_i| w_i,
// with c_i derived by the airframe loader from the faces' lever arms (docs/physics.md).
// Without wind, a level body falling along -z reaches v_t = sqrt(2 m g / (rho Cd A_z)).
#pragma once

#include <Eigen/Core>

#include "counterswarm/physics/quadrotor.h"

namespace counterswarm::physics {

/// Drag force (N) and torque (N·m), body frame, for air-relative velocity v_air_B (m/s)
/// and body rates w_B (rad/s).
inline void DragWrench(const QuadrotorParams& params, const Eigen::Vector3d& v_air_B,
                       const Eigen::Vector3d& w_B, Eigen::Vector3d* F_B, Eigen::Vector3d* tau_B) {
  const double k = 0.5 * params.air_density * params.linear_drag_coefficient;
  *F_B = -k * params.drag_area_B.cwiseProduct(v_air_B.cwiseAbs().cwiseProduct(v_air_B));
  *tau_B = -params.angular_drag_B.cwiseProduct(w_B.cwiseAbs().cwiseProduct(w_B));
}

/// Terminal speed (m/s) of a level body falling along -z in still air.
double TerminalSpeed(const QuadrotorParams& params);

}  // namespace counterswarm::physics
