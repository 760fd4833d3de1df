// Motors and rotors: first-order motor lag and the thrust / reaction torque of each rotor.
//
// The motor state m in [0, 1] follows the command u with time constant tau:
//   dm/dt = (u - m) / tau, integrated exactly over a substep h: m += (1 - e^(-h/tau)) (u - m).
// Rotor i then produces thrust T_i = max_thrust_i * f(m_i) along +z_B at p_BR_i and a
// reaction torque -spin_i * max_torque_i * f(c_i) about +z_B, with f(m) = m (linear,
// AirSim) or m^2 (quadratic rotor-speed law, rpm = m * max_rpm); c_i is the unfiltered
// command (AirSim) or the motor output m_i (airframe key motor.reaction_torque). Both scale
// with the air density ratio rho(h) / rho(0).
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

/// Total rotor force (N) and torque (N·m) in the body frame. Thrust follows the lagged
/// motor outputs `motor`; the reaction torque follows the sanitised command `command` when
/// params.torque_from_command (AirSim's RotorActuator: torque_scaler from
/// control_signal_input, thrust from control_signal_filtered), else `motor`. Both scale by
/// `density_ratio` = rho(h) / rho(0) (AirSim's air_density_ratio_).
inline void RotorWrench(const QuadrotorParams& params, const std::array<double, kNumRotors>& motor,
                        const std::array<double, kNumRotors>& command, double density_ratio,
                        Eigen::Vector3d* F_B, Eigen::Vector3d* tau_B) {
  const std::array<double, kNumRotors>& torque_signal = params.torque_from_command ? command : motor;
  double thrust_total = 0.0;
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumRotors; ++i) {
    const Rotor& r = params.rotors[i];
    const double thrust = r.max_thrust_n * density_ratio * ThrustFraction(params.thrust_model, motor[i]);
    thrust_total += thrust;
    // p x (0, 0, T) = (y T, -x T, 0); reaction torque -spin Q about z.
    tau.x() += r.p_BR.y() * thrust;
    tau.y() -= r.p_BR.x() * thrust;
    tau.z() -= r.spin * r.max_torque_nm * density_ratio * ThrustFraction(params.thrust_model, torque_signal[i]);
  }
  *F_B = Eigen::Vector3d(0.0, 0.0, thrust_total);
  *tau_B = tau;
}

/// Steady-state rotor wrench: thrust and torque both from `motor`, sea-level density.
inline void RotorWrench(const QuadrotorParams& params, const std::array<double, kNumRotors>& motor,
                        Eigen::Vector3d* F_B, Eigen::Vector3d* tau_B) {
  RotorWrench(params, motor, motor, 1.0, F_B, tau_B);
}

/// Rotor speed (rev/min) of rotor i at motor output m: m * max_rpm (quadratic model) or
/// sqrt(m) * max_rpm (linear thrust, where thrust ∝ rpm² implies rpm ∝ sqrt(m)).
double RotorRpm(const QuadrotorParams& params, int i, double m);

}  // namespace counterswarm::physics
