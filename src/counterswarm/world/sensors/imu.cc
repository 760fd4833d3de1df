#include "counterswarm/world/sensors/imu.h"

#include <algorithm>
#include <cmath>

namespace counterswarm::world::sensors {

namespace {

Eigen::Vector3d Normal3(Rng& rng) {
  const double x = rng.Normal();
  const double y = rng.Normal();
  const double z = rng.Normal();
  return {x, y, z};
}

// ImuSimple::addNoise.
void Sample(const ImuParams& p, const SensorTruth& truth, double dt_s, Rng& rng, ImuState* s) {
  ImuReading out = TrueImu(truth);
  const double sqrt_dt = std::sqrt(std::max(dt_s, kImuMinSampleTime));
  const double gyro_sigma_arw = p.gyro_arw_si() / sqrt_dt;
  out.angular_velocity_B += Normal3(rng) * gyro_sigma_arw + s->gyro_bias;
  const double gyro_sigma_bias =
      p.gyro_bias_stability_si() / std::sqrt(p.gyro_bias_stability_tau) * sqrt_dt;
  s->gyro_bias += Normal3(rng) * gyro_sigma_bias;
  const double accel_sigma_vrw = p.accel_vrw_si() / sqrt_dt;
  out.linear_acceleration_B += Normal3(rng) * accel_sigma_vrw + s->accel_bias;
  const double accel_sigma_bias =
      p.accel_bias_stability_si() / std::sqrt(p.accel_bias_stability_tau) * sqrt_dt;
  s->accel_bias += Normal3(rng) * accel_sigma_bias;
  s->output = out;
}

}  // namespace

ImuReading TrueImu(const SensorTruth& truth) {
  ImuReading r;
  r.time_s = truth.time_s;
  r.orientation = truth.q_WB;
  r.angular_velocity_B = truth.w_B;
  r.linear_acceleration_B = SpecificForce_B(truth.q_WB, truth.a_W, truth.gravity);
  r.valid = true;
  return r;
}

void ResetImu(const ImuParams& params, const SensorTruth& truth, Rng& rng, ImuState* state) {
  state->gyro_bias.setZero();
  state->accel_bias.setZero();
  Sample(params, truth, 0.0, rng, state);
}

void UpdateImu(const ImuParams& params, const SensorTruth& truth, double dt_s, Rng& rng,
               ImuState* state) {
  Sample(params, truth, dt_s, rng, state);
}

}  // namespace counterswarm::world::sensors
