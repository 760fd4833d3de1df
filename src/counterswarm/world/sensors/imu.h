// Inertial measurement unit: gyroscope + accelerometer with white noise and bias random
// walk, as AirSim's ImuSimple (AirLib/include/sensors/imu/ImuSimple.hpp; Woodman, "An
// introduction to inertial navigation", UCAM-CL-TR-696, sec. 3.2). Sampled every world
// tick (dt = tick); for each of the gyro and the accelerometer, per axis:
//     out  = truth + n1 * (rw / sqrt(dt)) + bias          rw = ARW (gyro) / VRW (accel)
//     bias = bias + n2 * (bias_stability / sqrt(tau)) * sqrt(dt)
// drawn in AirSim's order (gyro noise xyz, gyro bias xyz, accel noise xyz, accel bias xyz).
// The accelerometer measures specific force in the body frame, f_B = R_WB^T (a_W - g_W),
// g_W = (0, 0, -g), with a_W the mean acceleration over the tick (finite difference of the
// velocity; sensor_truth.h). The orientation is the ground truth (AirSim adds no noise to it).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "counterswarm/common/rng.h"
#include "counterswarm/world/sensors/sensor_params.h"
#include "counterswarm/world/sensors/sensor_truth.h"

namespace counterswarm::world::sensors {

/// AirSim's getImuData.
struct ImuReading {
  double time_s = 0.0;  // s, when sampled
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // q_WB (ground truth)
  Eigen::Vector3d angular_velocity_B = Eigen::Vector3d::Zero();     // rad/s, body FLU
  Eigen::Vector3d linear_acceleration_B = Eigen::Vector3d::Zero();  // m/s², specific force, FLU
  bool valid = false;
};

struct ImuState {
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   // rad/s
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  // m/s²
  ImuReading output;
};

/// AirSim's internal IMU sample time: the noise of a sample over dt uses max(dt, this).
inline constexpr double kImuMinSampleTime = 1.0 / 1000.0;  // s (ImuSimpleParams min_sample_time)

/// Specific force in the body frame, m/s²: R_WB^T (a_W + (0, 0, g)).
inline Eigen::Vector3d SpecificForce_B(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& a_W,
                                       double gravity) {
  return q_WB.conjugate() * (a_W + Eigen::Vector3d(0.0, 0.0, gravity));
}

/// The ideal IMU: ground truth, bit for bit.
ImuReading TrueImu(const SensorTruth& truth);
/// AirSim's reset: biases at the turn-on bias (0: calibrated) and one sample (dt = 0, i.e.
/// the internal min sample time).
void ResetImu(const ImuParams& params, const SensorTruth& truth, Rng& rng, ImuState* state);
/// One sample over dt seconds.
void UpdateImu(const ImuParams& params, const SensorTruth& truth, double dt_s, Rng& rng,
               ImuState* state);

}  // namespace counterswarm::world::sensors
