#include "counterswarm/control/mixer.h"

#include <algorithm>

namespace counterswarm::control {

MixerMatrix MakeMixer(const physics::QuadrotorParams& airframe) {
  MixerMatrix m;
  for (int i = 0; i < physics::kNumRotors; ++i) {
    const auto& r = airframe.rotors[i];
    m.sign[i] = Eigen::Vector3d(r.p_BR.y() >= 0 ? 1.0 : -1.0, r.p_BR.x() >= 0 ? -1.0 : 1.0,
                                r.spin > 0 ? -1.0 : 1.0);
  }
  return m;
}

physics::MotorCommand Mix(const MixerMatrix& mixer, double throttle,
                          const Eigen::Vector3d& torque_cmd) {
  double part[physics::kNumRotors];
  double lo = 0, hi = 0;
  for (int i = 0; i < physics::kNumRotors; ++i) {
    part[i] = mixer.sign[i].dot(torque_cmd);
    lo = i == 0 ? part[i] : std::min(lo, part[i]);
    hi = i == 0 ? part[i] : std::max(hi, part[i]);
  }
  // Torque spread wider than the signal range: scale the torque part down.
  if (hi - lo > 1.0) {
    const double s = 1.0 / (hi - lo);
    for (double& p : part) p *= s;
    lo *= s;
    hi *= s;
  }
  // Shift the throttle so every motor fits in [0, 1] (attitude before climb).
  const double t = std::clamp(throttle, -lo, 1.0 - hi);
  physics::MotorCommand out;
  for (int i = 0; i < physics::kNumRotors; ++i) out.u[i] = std::clamp(t + part[i], 0.0, 1.0);
  return out;
}

}  // namespace counterswarm::control
