// QuadX mixer: collective throttle + normalised (roll, pitch, yaw) torque commands -> four
// motor signals. The mixing signs come from the airframe's rotor geometry, so any rotor
// order works: roll sign = sign(y_R) (left rotors raise +x torque), pitch sign = -sign(x_R)
// (rear rotors raise +y torque, which lowers the nose), yaw sign = -spin (CW rotors push the
// body CCW). For the default order (0 FR CCW, 1 RL CCW, 2 FL CW, 3 RR CW):
//   u0 = t - r - p - y,  u1 = t + r + p - y,  u2 = t + r - p + y,  u3 = t - r + p + y.
// Saturation: throttle is shifted first so that the torque command fits in [0, 1]; if it
// still does not fit, the torque part is scaled down (attitude keeps priority over climb).
#pragma once

#include <array>

#include <Eigen/Core>

#include "counterswarm/physics/quadrotor.h"

namespace counterswarm::control {

/// Per-rotor mixing signs (+1/-1) for roll, pitch and yaw derived from the geometry.
struct MixerMatrix {
  std::array<Eigen::Vector3d, physics::kNumRotors> sign;  // (roll, pitch, yaw) per rotor
};

/// The mixing signs of an airframe.
MixerMatrix MakeMixer(const physics::QuadrotorParams& airframe);

/// Motor signals in [0, 1] for throttle t in [0, 1] and torque command (roll, pitch, yaw).
physics::MotorCommand Mix(const MixerMatrix& mixer, double throttle,
                          const Eigen::Vector3d& torque_cmd);

}  // namespace counterswarm::control
