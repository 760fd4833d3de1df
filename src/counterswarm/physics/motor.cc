#include "counterswarm/physics/motor.h"

#include <cmath>

namespace counterswarm::physics {

int SanitizeMotorCommand(MotorCommand* cmd) {
  int bad = 0;
  for (double& u : cmd->u) {
    if (!std::isfinite(u)) {
      u = 0.0;
      ++bad;
    } else {
      u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    }
  }
  return bad;
}

void RotorWrench(const QuadrotorParams& params, const std::array<double, kNumRotors>& motor,
                 Eigen::Vector3d* F_B, Eigen::Vector3d* tau_B) {
  double thrust_total = 0.0;
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumRotors; ++i) {
    const Rotor& r = params.rotors[i];
    const double f = ThrustFraction(params.thrust_model, motor[i]);
    const double thrust = r.max_thrust_n * f;
    thrust_total += thrust;
    // p x (0, 0, T) = (y T, -x T, 0); reaction torque -spin Q about z.
    tau.x() += r.p_BR.y() * thrust;
    tau.y() -= r.p_BR.x() * thrust;
    tau.z() -= r.spin * r.max_torque_nm * f;
  }
  *F_B = Eigen::Vector3d(0.0, 0.0, thrust_total);
  *tau_B = tau;
}

double RotorRpm(const QuadrotorParams& params, int i, double m) {
  const double max_rpm = params.rotors[i].max_rpm;
  m = m < 0 ? 0 : m;
  return params.thrust_model == ThrustModel::kLinear ? std::sqrt(m) * max_rpm : m * max_rpm;
}

}  // namespace counterswarm::physics
