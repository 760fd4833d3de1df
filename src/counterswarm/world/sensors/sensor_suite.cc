#include "counterswarm/world/sensors/sensor_suite.h"

#include <bit>

namespace counterswarm::world::sensors {

Rng SensorRng(uint64_t seed, int drone, SensorKind kind) {
  // A seed of its own (never the world's spawn stream), one stream per (drone, sensor).
  return Rng(HashCombine(seed, 0x5E4505u),
             static_cast<uint64_t>(drone) * 4u + static_cast<uint64_t>(kind) + 1u);
}

void InitSensors(const SensorSettings& s, int64_t tick_ns, DroneSensorState* x) {
  InitGps(s.gps, tick_ns, &x->gps);
  InitBarometer(s.barometer, tick_ns, &x->baro);
  InitMagnetometer(s.magnetometer, tick_ns, &x->mag);
}

void ResetSensors(const SensorSettings& s, const SensorTruth& truth, int64_t now_ns,
                  uint64_t seed, int drone, bool hot, DroneSensorState* x) {
  x->imu_rng = SensorRng(seed, drone, SensorKind::kImu);
  x->gps_rng = SensorRng(seed, drone, SensorKind::kGps);
  x->baro_rng = SensorRng(seed, drone, SensorKind::kBarometer);
  x->mag_rng = SensorRng(seed, drone, SensorKind::kMagnetometer);
  if (!s.noise) {
    if (s.imu.enabled) x->imu.output = TrueImu(truth);
    if (s.gps.enabled) x->gps.pipe.output = TrueGps(truth);
    if (s.barometer.enabled) x->baro.pipe.output = TrueBarometer(s.barometer, truth);
    if (s.magnetometer.enabled) x->mag.pipe.output = TrueMagnetometer(s.magnetometer, truth);
    return;
  }
  if (s.imu.enabled) ResetImu(s.imu, truth, x->imu_rng, &x->imu);
  if (s.gps.enabled) ResetGps(s.gps, truth, now_ns, hot, x->gps_rng, &x->gps);
  if (s.barometer.enabled) ResetBarometer(s.barometer, truth, now_ns, hot, x->baro_rng, &x->baro);
  if (s.magnetometer.enabled) {
    ResetMagnetometer(s.magnetometer, truth, now_ns, hot, x->mag_rng, &x->mag);
  }
}

void UpdateSensors(const SensorSettings& s, const SensorTruth& truth, int64_t now_ns, double dt_s,
                   DroneSensorState* x) {
  if (!s.noise) {
    if (s.imu.enabled) x->imu.output = TrueImu(truth);
    if (s.gps.enabled) x->gps.pipe.output = TrueGps(truth);
    if (s.barometer.enabled) x->baro.pipe.output = TrueBarometer(s.barometer, truth);
    if (s.magnetometer.enabled) x->mag.pipe.output = TrueMagnetometer(s.magnetometer, truth);
    return;
  }
  if (s.imu.enabled) UpdateImu(s.imu, truth, dt_s, x->imu_rng, &x->imu);
  if (s.gps.enabled) UpdateGps(s.gps, truth, now_ns, dt_s, x->gps_rng, &x->gps);
  if (s.barometer.enabled) UpdateBarometer(s.barometer, truth, now_ns, x->baro_rng, &x->baro);
  if (s.magnetometer.enabled) {
    UpdateMagnetometer(s.magnetometer, truth, now_ns, x->mag_rng, &x->mag);
  }
}

void FlushSensors(const SensorSettings& s, const SensorTruth& truth, int64_t now_ns,
                  DroneSensorState* x) {
  if (!s.noise) {
    UpdateSensors(s, truth, now_ns, 0.0, x);
    return;
  }
  // The IMU has no pipeline: its output is re-sampled at the new state (dt = 0).
  if (s.imu.enabled) UpdateImu(s.imu, truth, 0.0, x->imu_rng, &x->imu);
  if (s.gps.enabled) FlushGps(s.gps, truth, now_ns, x->gps_rng, &x->gps);
  if (s.barometer.enabled) FlushBarometer(s.barometer, truth, now_ns, x->baro_rng, &x->baro);
  if (s.magnetometer.enabled) FlushMagnetometer(s.magnetometer, truth, now_ns, x->mag_rng, &x->mag);
}

namespace {

uint64_t Bits(double x) { return std::bit_cast<uint64_t>(x); }

uint64_t Hash3(uint64_t h, const Eigen::Vector3d& v) {
  for (int k = 0; k < 3; ++k) h = HashCombine(h, Bits(v[k]));
  return h;
}

uint64_t HashReading(uint64_t h, const ImuReading& r) {
  h = HashCombine(h, Bits(r.time_s));
  for (int k = 0; k < 4; ++k) h = HashCombine(h, Bits(r.orientation.coeffs()[k]));
  h = Hash3(h, r.angular_velocity_B);
  h = Hash3(h, r.linear_acceleration_B);
  return HashCombine(h, r.valid ? 1u : 0u);
}

uint64_t HashReading(uint64_t h, const GpsReading& r) {
  h = HashCombine(h, Bits(r.time_s));
  h = Hash3(h, r.p_W);
  h = Hash3(h, r.v_W);
  h = HashCombine(h, Bits(r.eph_m));
  h = HashCombine(h, Bits(r.epv_m));
  return HashCombine(h, (r.valid ? 1u : 0u) | (static_cast<uint64_t>(r.fix) << 1));
}

uint64_t HashReading(uint64_t h, const BarometerReading& r) {
  h = HashCombine(h, Bits(r.time_s));
  h = HashCombine(h, Bits(r.altitude_m));
  h = HashCombine(h, Bits(r.pressure_pa));
  return HashCombine(h, r.valid ? 1u : 0u);
}

uint64_t HashReading(uint64_t h, const MagnetometerReading& r) {
  h = HashCombine(h, Bits(r.time_s));
  h = Hash3(h, r.field_B);
  return HashCombine(h, r.valid ? 1u : 0u);
}

template <class T>
uint64_t HashPipeline(uint64_t h, const SamplePipeline<T>& p) {
  h = HashCombine(h, static_cast<uint64_t>(p.limiter.last_ns));
  h = HashCombine(h, (p.limiter.startup_complete ? 1u : 0u) | (p.limiter.interval_complete ? 2u : 0u));
  h = HashReading(h, p.output);
  h = HashReading(h, p.delay.output());
  p.delay.ForEach([&](const T& v, int64_t t) {
    h = HashReading(h, v);
    h = HashCombine(h, static_cast<uint64_t>(t));
  });
  return h;
}

}  // namespace

uint64_t HashSensors(const SensorSettings& s, const DroneSensorState& x) {
  uint64_t h = 0x5E4505;
  if (s.imu.enabled) {
    h = HashCombine(h, x.imu_rng.StateHash());
    h = Hash3(h, x.imu.gyro_bias);
    h = Hash3(h, x.imu.accel_bias);
    h = HashReading(h, x.imu.output);
  }
  if (s.gps.enabled) {
    h = HashCombine(h, x.gps_rng.StateHash());
    h = HashCombine(h, Bits(x.gps.eph.output));
    h = HashCombine(h, Bits(x.gps.epv.output));
    h = HashPipeline(h, x.gps.pipe);
  }
  if (s.barometer.enabled) {
    h = HashCombine(h, x.baro_rng.StateHash());
    h = HashCombine(h, Bits(x.baro.pressure_factor.x));
    h = HashCombine(h, static_cast<uint64_t>(x.baro.drift_last_ns));
    h = HashPipeline(h, x.baro.pipe);
  }
  if (s.magnetometer.enabled) {
    h = HashCombine(h, x.mag_rng.StateHash());
    h = Hash3(h, x.mag.bias);
    h = HashPipeline(h, x.mag.pipe);
  }
  return h;
}

}  // namespace counterswarm::world::sensors
