#include "counterswarm/world/sensors/sensor_params.h"

#include <cmath>
#include <numbers>

#include "counterswarm/common/check.h"

namespace counterswarm::world::sensors {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// x finite and in [lo, hi].
void CheckRange(double x, double lo, double hi, const char* key, const char* unit) {
  ThrowUnless(std::isfinite(x) && x >= lo && x <= hi, "sensors.{} must be in [{}, {}] {}, got {}",
              key, lo, hi, unit, x);
}

// x finite and in (0, hi].
void CheckPositive(double x, double hi, const char* key, const char* unit) {
  ThrowUnless(std::isfinite(x) && x > 0 && x <= hi, "sensors.{} must be in (0, {}] {}, got {}",
              key, hi, unit, x);
}

}  // namespace

// AirSim's unit conversions (ImuSimpleParams.hpp initializeFromSettings).
double ImuParams::gyro_arw_si() const { return angular_random_walk / std::sqrt(3600.0) * kDeg; }
double ImuParams::gyro_bias_stability_si() const { return gyro_bias_stability / 3600.0 * kDeg; }
double ImuParams::accel_vrw_si() const { return velocity_random_walk * kStandardGravity / 1.0e3; }
double ImuParams::accel_bias_stability_si() const {
  return accel_bias_stability * 1e-6 * kStandardGravity;
}

void ImuParams::Validate() const {
  CheckRange(angular_random_walk, 0, 1e4, "imu.angular_random_walk", "deg/sqrt(h)");
  CheckPositive(gyro_bias_stability_tau, 1e7, "imu.gyro_bias_stability_tau", "s");
  CheckRange(gyro_bias_stability, 0, 1e6, "imu.gyro_bias_stability", "deg/h");
  CheckRange(velocity_random_walk, 0, 1e4, "imu.velocity_random_walk", "mg/sqrt(Hz)");
  CheckPositive(accel_bias_stability_tau, 1e7, "imu.accel_bias_stability_tau", "s");
  CheckRange(accel_bias_stability, 0, 1e7, "imu.accel_bias_stability", "ug");
}

namespace {

// The pipeline keys every sampled sensor shares (sample_pipeline.h).
void CheckPipeline(const char* sensor, double latency, double frequency, double startup) {
  const std::string s(sensor);
  CheckRange(latency, 0, 10, (s + ".update_latency").c_str(), "s");
  CheckPositive(frequency, 1e4, (s + ".update_frequency").c_str(), "Hz");
  CheckRange(startup, 0, 3600, (s + ".startup_delay").c_str(), "s");
}

}  // namespace

void GpsParams::Validate() const {
  CheckPositive(eph_time_constant, 1e5, "gps.eph_time_constant", "s");
  CheckPositive(epv_time_constant, 1e5, "gps.epv_time_constant", "s");
  CheckRange(eph_initial, 0, 1e5, "gps.eph_initial", "m");
  CheckRange(epv_initial, 0, 1e5, "gps.epv_initial", "m");
  CheckRange(eph_final, 0, 1e5, "gps.eph_final", "m");
  CheckRange(epv_final, 0, 1e5, "gps.epv_final", "m");
  CheckRange(eph_min_3d, 0, 1e5, "gps.eph_min_3d", "m");
  CheckRange(eph_min_2d, 0, 1e5, "gps.eph_min_2d", "m");
  ThrowUnless(eph_min_3d <= eph_min_2d,
              "sensors.gps.eph_min_3d ({} m) must be <= sensors.gps.eph_min_2d ({} m)", eph_min_3d,
              eph_min_2d);
  CheckPipeline("gps", update_latency, update_frequency, startup_delay);
  CheckRange(position_noise_scale, 0, 100, "gps.position_noise_scale", "(sigma / eph)");
  CheckRange(velocity_noise_sigma, 0, 100, "gps.velocity_noise_sigma", "m/s");
}

DriftModel ParseDriftModel(const std::string& name) {
  if (name == "airsim") return DriftModel::kAirSim;
  if (name == "gauss_markov") return DriftModel::kGaussMarkov;
  throw Error(fmt::format(
      "sensors.barometer.drift_model must be one of airsim, gauss_markov; got '{}'", name));
}

const char* DriftModelName(DriftModel model) {
  return model == DriftModel::kAirSim ? "airsim" : "gauss_markov";
}

void BarometerParams::Validate() const {
  CheckRange(qnh, 800, 1200, "barometer.qnh", "hPa");
  CheckRange(pressure_factor_sigma, 0, 0.5, "barometer.pressure_factor_sigma", "(1)");
  CheckPositive(pressure_factor_tau, 1e7, "barometer.pressure_factor_tau", "s");
  CheckRange(uncorrelated_noise_sigma, 0, 1e4, "barometer.uncorrelated_noise_sigma", "Pa");
  CheckPipeline("barometer", update_latency, update_frequency, startup_delay);
  ParseDriftModel(drift_model);
}

void MagnetometerParams::Validate() const {
  CheckRange(noise_sigma, 0, 100, "magnetometer.noise_sigma", "gauss");
  CheckRange(scale_factor, 0, 100, "magnetometer.scale_factor", "(1)");
  CheckRange(noise_bias, 0, 100, "magnetometer.noise_bias", "gauss");
  CheckPipeline("magnetometer", update_latency, update_frequency, startup_delay);
  for (double b : field_gauss) {
    CheckRange(b, -100, 100, "magnetometer.field_gauss", "gauss (each component)");
  }
}

void SensorSettings::Validate() const {
  CheckRange(origin_latitude_deg, -89.9, 89.9, "origin_latitude_deg", "deg");
  CheckRange(origin_longitude_deg, -180, 180, "origin_longitude_deg", "deg");
  imu.Validate();
  gps.Validate();
  barometer.Validate();
  magnetometer.Validate();
}

}  // namespace counterswarm::world::sensors
