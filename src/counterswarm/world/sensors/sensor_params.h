// Parameters of the on-board sensor models (section [sensors] of the world settings;
// docs/sensors.md has every model, its equations and every key).
//
// Keys are AirSim's settings.json names in snake_case and in AirSim's units (so that a
// user can carry values over from an AirSim "Sensors" block: AngularRandomWalk ->
// angular_random_walk, deg/sqrt(h)); the defaults are AirSim's, each citing the AirLib file
// it comes from. Keys that AirSim does not have (GPS position and velocity noise, the
// constant magnetic field, the barometer drift form, the origin geopoint's latitude and
// longitude) say so. Every sensor is off by default: a world without sensors steps exactly
// as before (same cost, same StateHash).
#pragma once

#include <array>
#include <string>

namespace counterswarm::world::sensors {

/// AirSim's EarthUtils constants (AirLib/include/common/EarthUtils.hpp).
inline constexpr double kSeaLevelPressurePa = 101325.0;  // EarthUtils::SeaLevelPressure
inline constexpr double kEarthRadiusM = 6378137.0;        // EARTH_RADIUS (Common.hpp)
inline constexpr double kStandardGravity = 9.80665;       // EarthUtils::Gravity, m/s²

/// Accelerometer + gyroscope ([sensors.imu]; AirLib sensors/imu/ImuSimpleParams.hpp, MPU 6000).
struct ImuParams {
  bool enabled = false;
  // Gyro angular random walk, deg/sqrt(h) (ImuSimpleParams gyro.arw = 0.30 deg/sqrt(h)).
  double angular_random_walk = 0.30;
  // Gyro bias stability correlation time, s (gyro.tau = 500).
  double gyro_bias_stability_tau = 500.0;
  // Gyro bias stability, deg/h (gyro.bias_stability = 4.6 deg/h).
  double gyro_bias_stability = 4.6;
  // Accelerometer velocity random walk, mg/sqrt(Hz) (accel.vrw = 0.24 mg).
  double velocity_random_walk = 0.24;
  // Accelerometer bias stability correlation time, s (accel.tau = 800).
  double accel_bias_stability_tau = 800.0;
  // Accelerometer bias stability, ug (accel.bias_stability = 36 ug).
  double accel_bias_stability = 36.0;

  /// SI values: rad/sqrt(s), rad/s, m/s²/sqrt(Hz) (= m/s/sqrt(s)), m/s² (AirSim's conversions).
  double gyro_arw_si() const;
  double gyro_bias_stability_si() const;
  double accel_vrw_si() const;
  double accel_bias_stability_si() const;

  template <class V>
  void Visit(V& v) {
    v("enabled", enabled);
    v("angular_random_walk", angular_random_walk);
    v("gyro_bias_stability_tau", gyro_bias_stability_tau);
    v("gyro_bias_stability", gyro_bias_stability);
    v("velocity_random_walk", velocity_random_walk);
    v("accel_bias_stability_tau", accel_bias_stability_tau);
    v("accel_bias_stability", accel_bias_stability);
  }
  void Validate() const;
};

/// GNSS receiver ([sensors.gps]; AirLib sensors/gps/GpsSimpleParams.hpp).
struct GpsParams {
  bool enabled = false;
  double eph_time_constant = 0.9;  // s, eph first-order filter (GpsSimpleParams: 0.9)
  double epv_time_constant = 0.9;  // s, epv filter (0.9)
  double eph_initial = 100.0;      // m, horizontal accuracy at a cold start (100: no fix)
  double epv_initial = 100.0;      // m, vertical accuracy at a cold start (100)
  double eph_final = 0.1;          // m, converged horizontal accuracy (0.1)
  double epv_final = 0.1;          // m, converged vertical accuracy (0.1)
  double eph_min_3d = 3.0;         // m, eph at or below this: 3-D fix (3)
  double eph_min_2d = 4.0;         // m, eph at or below this: 2-D fix (4)
  double update_latency = 0.2;     // s, sample to output delay (0.2)
  double update_frequency = 50.0;  // Hz, sample rate (50)
  double startup_delay = 1.0;      // s, no output before this after a cold start (1)
  // Not in AirSim (its GPS reports eph/epv but returns the exact position): white position
  // noise per sample, sigma = position_noise_scale * eph per horizontal axis (east, north)
  // and position_noise_scale * epv vertically, m. 0 = AirSim's noise-free position.
  double position_noise_scale = 1.0;
  // Not in AirSim: white velocity noise per axis, m/s (0.05 = u-blox NEO-M8 velocity
  // accuracy, datasheet UBX-15031086 "Velocity accuracy 0.05 m/s"). 0 = AirSim's exact velocity.
  double velocity_noise_sigma = 0.05;

  template <class V>
  void Visit(V& v) {
    v("enabled", enabled);
    v("eph_time_constant", eph_time_constant);
    v("epv_time_constant", epv_time_constant);
    v("eph_initial", eph_initial);
    v("epv_initial", epv_initial);
    v("eph_final", eph_final);
    v("epv_final", epv_final);
    v("eph_min_3d", eph_min_3d);
    v("eph_min_2d", eph_min_2d);
    v("update_latency", update_latency);
    v("update_frequency", update_frequency);
    v("startup_delay", startup_delay);
    v("position_noise_scale", position_noise_scale);
    v("velocity_noise_sigma", velocity_noise_sigma);
  }
  void Validate() const;
};

/// How the barometer's pressure factor drifts (key barometer.drift_model).
enum class DriftModel {
  kAirSim,       // "airsim": AirSim's GaussianMarkov.hpp update x = a x + (1 - a) sigma n
  kGaussMarkov,  // "gauss_markov": the first-order Gauss-Markov process of stationary std sigma,
                 // x = a x + sigma sqrt(1 - a²) n (what the AirSim params comment describes)
};
DriftModel ParseDriftModel(const std::string& name);
const char* DriftModelName(DriftModel model);

/// Barometric altimeter ([sensors.barometer]; AirLib sensors/barometer/BarometerSimpleParams.hpp,
/// MEAS MS5611).
struct BarometerParams {
  bool enabled = false;
  double qnh = kSeaLevelPressurePa / 100.0;  // hPa, sea-level pressure setting (1013.25)
  double pressure_factor_sigma = 0.001825;  // 1, drift of the pressure factor (0.0365f / 20)
  double pressure_factor_tau = 3600.0;         // s, its correlation time (3600)
  double uncorrelated_noise_sigma = 2.7;  // Pa, white pressure noise (0.027f * 100: 0.027 mbar)
  double update_latency = 0.0;     // s (0)
  double update_frequency = 50.0;  // Hz (50)
  double startup_delay = 0.0;      // s (0)
  std::string drift_model = "airsim";  // not in AirSim: "airsim" | "gauss_markov" (DriftModel)

  template <class V>
  void Visit(V& v) {
    v("enabled", enabled);
    v("qnh", qnh);
    v("pressure_factor_sigma", pressure_factor_sigma);
    v("pressure_factor_tau", pressure_factor_tau);
    v("uncorrelated_noise_sigma", uncorrelated_noise_sigma);
    v("update_latency", update_latency);
    v("update_frequency", update_frequency);
    v("startup_delay", startup_delay);
    v("drift_model", drift_model);
  }
  void Validate() const;
};

/// Three-axis magnetometer ([sensors.magnetometer]; AirLib
/// sensors/magnetometer/MagnetometerSimpleParams.hpp).
struct MagnetometerParams {
  bool enabled = false;
  double noise_sigma = 0.005;  // gauss, white noise per axis (5 mgauss)
  double scale_factor = 1.0;   // 1, scale error (1)
  double noise_bias = 0.0;     // gauss, constant bias per axis uniform in ±noise_bias (0)
  double update_latency = 0.0;     // s (0)
  double update_frequency = 50.0;  // Hz (50)
  double startup_delay = 0.0;      // s (0)
  // Not an AirSim key: the Earth field in the world frame (ENU), gauss. AirSim's default is
  // its dipole model; this is AirSim's constant reference source ("Constant magnetic field
  // for Seattle", MagnetometerSimple.hpp: NED (0.34252, 0.09805, 0.93438)) in ENU.
  std::array<double, 3> field_gauss = {0.09805, 0.34252, -0.93438};

  template <class V>
  void Visit(V& v) {
    v("enabled", enabled);
    v("noise_sigma", noise_sigma);
    v("scale_factor", scale_factor);
    v("noise_bias", noise_bias);
    v("update_latency", update_latency);
    v("update_frequency", update_frequency);
    v("startup_delay", startup_delay);
    v("field_gauss", field_gauss);
  }
  void Validate() const;
};

/// The [sensors] section: global switches, the origin geopoint and one table per sensor.
struct SensorSettings {
  // false: every enabled sensor is ideal: the ground truth of the current tick, bit for bit
  // (no noise, bias, drift, scale error, latency, rate limit or startup delay).
  bool noise = true;
  // Geodetic origin of world (0, 0) for GPS latitude/longitude, deg (AirSim's default
  // OriginGeopoint, AirSimSettings.hpp: 47.641468, -122.140165). Its altitude is
  // physics.origin_altitude_m.
  double origin_latitude_deg = 47.641468;
  double origin_longitude_deg = -122.140165;
  ImuParams imu;
  GpsParams gps;
  BarometerParams barometer;
  MagnetometerParams magnetometer;

  /// Whether any sensor is enabled (a world with none does no sensor work).
  bool any_enabled() const {
    return imu.enabled || gps.enabled || barometer.enabled || magnetometer.enabled;
  }

  template <class V>
  void Visit(V& v) {
    v("noise", noise);
    v("origin_latitude_deg", origin_latitude_deg);
    v("origin_longitude_deg", origin_longitude_deg);
    v.Section("imu", imu);
    v.Section("gps", gps);
    v.Section("barometer", barometer);
    v.Section("magnetometer", magnetometer);
  }
  /// Throws Error naming the key (sensors.<sensor>.<key>), the value and the range.
  void Validate() const;
};

}  // namespace counterswarm::world::sensors
