// Motors and rotors: first-order motor lag and the thrust / reaction torque of each rotor.
//
// The motor state m in [0, 1] follows the command u with time constant tau:
//   dm/dt = (u - m) / tau, integrated exactly over a substep h: m += (1 - e^(-h/tau)) (u - m).
// Rotor i then produces thrust T_i = max_thrust_i * f(m_i) along +z_B at p_BR_i and a
// reaction torque -spin_i * max_torque_i * f(m_i) about +z_B, with f(m) = m (linear,
// AirSim) or m^2 (quadratic rotor-speed law, rpm = m * max_rpm).
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "counterswarm/physics/quadrotor.h"

namespace counterswarm::physics {

/// Replaces NaN/Inf entries of `cmd` by 0 and clamps the rest to [0, 1]; returns the
/// number of non-finite entries replaced.
int SanitizeMotorCommand(MotorCommand* cmd);

/// Fraction of the gap to the command that the motor closes in one step of dt seconds.
inline double MotorLagAlpha(double tau_s, double dt) {
  return tau_s > 0 ? 1.0 - std::exp(-dt / tau_s) : 1.0;
}

/// Moves the motor outputs toward the (sanitised) command by factor alpha.
inline void UpdateMotors(const MotorCommand& cmd, double alpha, QuadrotorState* state) {
  for (int i = 0; i < kNumRotors; ++i) state->motor[i] += alpha * (cmd.u[i] - state->motor[i]);
}

/// Total rotor force (N) and torque (N·m) in the body frame for motor outputs `motor`.
void RotorWrench(const QuadrotorParams& params, const std::array<double, kNumRotors>& motor,
                 Eigen::Vector3d* F_B, Eigen::Vector3d* tau_B);

/// Rotor speed (rev/min) of rotor i at motor output m: m * max_rpm (quadratic model) or
/// sqrt(m) * max_rpm (linear thrust, where thrust ∝ rpm² implies rpm ∝ sqrt(m)).
double RotorRpm(const QuadrotorParams& params, int i, double m);

}  // namespace counterswarm::physics
