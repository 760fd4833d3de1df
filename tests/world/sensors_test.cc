// The on-board sensor models (world/sensors/, docs/sensors.md): noise statistics against
// their parameters, the GPS pipeline (rate, latency, startup, eph convergence), barometer
// drift, the magnetometer's body-frame field, ideal sensors bit for bit, seeding,
// independence, threads, snapshot/restore and teleports.
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/rng.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/math/rotations.h"
#include "counterswarm/physics/airframe.h"
#include "counterswarm/world/maps.h"
#include "counterswarm/world/sensors/barometer.h"
#include "counterswarm/world/sensors/gauss_markov.h"
#include "counterswarm/world/sensors/gps.h"
#include "counterswarm/world/sensors/imu.h"
#include "counterswarm/world/sensors/magnetometer.h"
#include "counterswarm/world/sensors/sensor_suite.h"
#include "counterswarm/world/world.h"
#include "support/allocation_counter.h"
#include "support/error_of.h"


namespace counterswarm::world::sensors {
namespace {

using counterswarm::testing::ErrorOf;

constexpr double kTick = 0.02;
constexpr int64_t kTickNs = 20'000'000;

// Mean and (unbiased) variance of xs.
struct Moments {
  double mean = 0, var = 0;
};
Moments MomentsOf(const std::vector<double>& xs) {
  double m = 0;
  for (double x : xs) m += x;
  m /= static_cast<double>(xs.size());
  double v = 0;
  for (double x : xs) v += (x - m) * (x - m);
  return {m, v / static_cast<double>(xs.size() - 1)};
}

SensorTruth StaticTruth() {
  SensorTruth t;
  t.p_W = Eigen::Vector3d(3, -2, 10);
  t.q_WB = math::QuatFromEuler(0.1, -0.2, 0.7);
  t.w_B = Eigen::Vector3d(0.3, -0.1, 0.05);
  t.origin.altitude_m = 122;
  t.origin.latitude_deg = 47.641468;
  t.origin.longitude_deg = -122.140165;
  return t;
}

SensorSettings AllOn(bool noise = true) {
  SensorSettings s;
  s.noise = noise;
  s.imu.enabled = s.gps.enabled = s.barometer.enabled = s.magnetometer.enabled = true;
  return s;
}

// ------------------------------------------------------------------- parameters

TEST(SensorParams, DefaultsAreAirSims) {
  const SensorSettings s;
  EXPECT_FALSE(s.any_enabled()) << "sensors are opt-in";
  EXPECT_TRUE(s.noise);
  // ImuSimpleParams.hpp conversions.
  EXPECT_NEAR(s.imu.gyro_arw_si(), 0.30 / 60.0 * std::numbers::pi / 180, 1e-15);
  EXPECT_NEAR(s.imu.gyro_bias_stability_si(), 4.6 / 3600 * std::numbers::pi / 180, 1e-15);
  EXPECT_NEAR(s.imu.accel_vrw_si(), 0.24e-3 * 9.80665, 1e-15);
  EXPECT_NEAR(s.imu.accel_bias_stability_si(), 36e-6 * 9.80665, 1e-15);
  EXPECT_EQ(s.imu.gyro_bias_stability_tau, 500);
  EXPECT_EQ(s.imu.accel_bias_stability_tau, 800);
  // GpsSimpleParams.hpp, BarometerSimpleParams.hpp, MagnetometerSimpleParams.hpp.
  EXPECT_EQ(s.gps.eph_initial, 100);
  EXPECT_EQ(s.gps.eph_final, 0.1);
  EXPECT_EQ(s.gps.update_latency, 0.2);
  EXPECT_EQ(s.gps.update_frequency, 50);
  EXPECT_EQ(s.gps.startup_delay, 1);
  EXPECT_NEAR(s.barometer.pressure_factor_sigma, 0.0365 / 20, 1e-18);
  EXPECT_EQ(s.barometer.pressure_factor_tau, 3600);
  EXPECT_NEAR(s.barometer.uncorrelated_noise_sigma, 2.7, 1e-12);
  EXPECT_EQ(s.magnetometer.noise_sigma, 0.005);
  s.Validate();
}

TEST(SensorParams, RangeErrorsNameTheKey) {
  SensorSettings s;
  s.gps.update_frequency = 0;
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("sensors.gps.update_frequency"), std::string::npos);
  s = SensorSettings{};
  s.imu.gyro_bias_stability_tau = -1;
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("sensors.imu.gyro_bias_stability_tau"),
            std::string::npos);
  s = SensorSettings{};
  s.barometer.drift_model = "pink";
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("airsim, gauss_markov"), std::string::npos);
  s = SensorSettings{};
  s.magnetometer.noise_sigma = std::nan("");
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("sensors.magnetometer.noise_sigma"),
            std::string::npos);
  s = SensorSettings{};
  s.gps.eph_min_3d = 5;  // > eph_min_2d = 4
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("eph_min_3d"), std::string::npos);
}

// ------------------------------------------------------------------- IMU

TEST(Imu, WhiteNoiseStdMatchesRandomWalkOverSqrtDt) {
  ImuParams p;
  p.gyro_bias_stability = 0;  // no bias: pure white noise
  p.accel_bias_stability = 0;
  const SensorTruth t = StaticTruth();
  const ImuReading truth = TrueImu(t);
  Rng rng(7, 1);
  ImuState s;
  ResetImu(p, t, rng, &s);
  std::vector<double> gx, az;
  for (int k = 0; k < 40000; ++k) {
    UpdateImu(p, t, kTick, rng, &s);
    gx.push_back(s.output.angular_velocity_B.x() - truth.angular_velocity_B.x());
    az.push_back(s.output.linear_acceleration_B.z() - truth.linear_acceleration_B.z());
    EXPECT_EQ(s.output.orientation.coeffs(), t.q_WB.coeffs()) << "AirSim adds no orientation noise";
  }
  const double gyro_sigma = p.gyro_arw_si() / std::sqrt(kTick);    // 6.17e-4 rad/s
  const double accel_sigma = p.accel_vrw_si() / std::sqrt(kTick);  // 0.0166 m/s²
  const Moments g = MomentsOf(gx), a = MomentsOf(az);
  EXPECT_NEAR(std::sqrt(g.var), gyro_sigma, 0.02 * gyro_sigma);
  EXPECT_NEAR(std::sqrt(a.var), accel_sigma, 0.02 * accel_sigma);
  EXPECT_NEAR(g.mean, 0.0, 4 * gyro_sigma / std::sqrt(40000.0));
  EXPECT_NEAR(a.mean, 0.0, 4 * accel_sigma / std::sqrt(40000.0));
}

TEST(Imu, BiasRandomWalkVarianceGrowsAsBiasStabilitySquaredOverTauTimesT) {
  const ImuParams p;  // AirSim's defaults
  const SensorTruth t = StaticTruth();
  const int streams = 3000, steps = 500;  // 10 s each
  std::vector<double> g5, g10, a10;
  for (int k = 0; k < streams; ++k) {
    Rng rng(11, static_cast<uint64_t>(k));
    ImuState s;
    ResetImu(p, t, rng, &s);  // one sample at dt = 1 ms
    for (int i = 0; i < steps; ++i) {
      UpdateImu(p, t, kTick, rng, &s);
      if (i == steps / 2 - 1) g5.push_back(s.gyro_bias.x());
    }
    g10.push_back(s.gyro_bias.y());
    a10.push_back(s.accel_bias.z());
  }
  const double T = steps * kTick + kImuMinSampleTime;
  const double gvar = std::pow(p.gyro_bias_stability_si(), 2) / p.gyro_bias_stability_tau;
  const double avar = std::pow(p.accel_bias_stability_si(), 2) / p.accel_bias_stability_tau;
  const Moments m10 = MomentsOf(g10), m5 = MomentsOf(g5), ma = MomentsOf(a10);
  // Relative std of a variance estimate of 3000 samples: sqrt(2 / 3000) = 2.6 %.
  EXPECT_NEAR(m10.var, gvar * T, 0.12 * gvar * T);
  EXPECT_NEAR(m5.var, gvar * (T / 2), 0.12 * gvar * T / 2);
  EXPECT_NEAR(ma.var, avar * T, 0.12 * avar * T);
  EXPECT_NEAR(m10.mean, 0.0, 4 * std::sqrt(gvar * T / streams));
  EXPECT_NEAR(ma.mean, 0.0, 4 * std::sqrt(avar * T / streams));
}

TEST(Imu, AtRestTheAccelerometerReadsPlusGInTheBodyFrame) {
  SensorTruth t = StaticTruth();
  t.q_WB = Eigen::Quaterniond::Identity();
  t.w_B.setZero();
  const ImuReading r = TrueImu(t);
  EXPECT_EQ(r.linear_acceleration_B, Eigen::Vector3d(0, 0, t.gravity));
  // Rolled 90 deg to the right (positive roll): gravity's reaction along +y_B... left side up.
  t.q_WB = math::QuatFromEuler(std::numbers::pi / 2, 0, 0);
  const Eigen::Vector3d f = TrueImu(t).linear_acceleration_B;
  EXPECT_NEAR(f.x(), 0, 1e-12);
  EXPECT_NEAR(std::abs(f.y()), t.gravity, 1e-12);
  EXPECT_NEAR(f.z(), 0, 1e-12);
  // Free fall: a = -g, specific force 0.
  t.a_W = Eigen::Vector3d(0, 0, -t.gravity);
  EXPECT_NEAR(TrueImu(t).linear_acceleration_B.norm(), 0, 1e-12);
}

// ------------------------------------------------------------------- Gauss-Markov

TEST(GaussMarkov, StationaryVarianceOfBothForms) {
  const double tau = 1.0, sigma = 2.0;
  for (DriftModel form : {DriftModel::kAirSim, DriftModel::kGaussMarkov}) {
    std::vector<double> xs;
    for (int k = 0; k < 5000; ++k) {
      Rng rng(3, static_cast<uint64_t>(k));
      GaussMarkovState s;
      for (int i = 0; i < 400; ++i) StepGaussMarkov(form, tau, sigma, kTick, rng, &s);  // 8 tau
      xs.push_back(s.x);
    }
    const double want = GaussMarkovStationaryVariance(form, tau, sigma, kTick);
    const Moments m = MomentsOf(xs);
    EXPECT_NEAR(m.var, want, 0.08 * want) << DriftModelName(form);
    EXPECT_NEAR(m.mean, 0.0, 4 * std::sqrt(want / 5000)) << DriftModelName(form);
  }
  EXPECT_DOUBLE_EQ(GaussMarkovStationaryVariance(DriftModel::kGaussMarkov, tau, sigma, kTick), 4.0);
  const double a = std::exp(-kTick / tau);
  EXPECT_DOUBLE_EQ(GaussMarkovStationaryVariance(DriftModel::kAirSim, tau, sigma, kTick),
                   4.0 * (1 - a) / (1 + a));
}

// ------------------------------------------------------------------- barometer

TEST(Barometer, WhiteNoiseStdInAltitudeAndNearlyUnbiasedMean) {
  BarometerParams p;
  p.pressure_factor_sigma = 0;  // white noise only
  const SensorTruth t = StaticTruth();
  const double alt = t.origin.altitude_m + t.p_W.z();  // 132 m
  Rng rng(5, 2);
  BarometerState s;
  InitBarometer(p, kTickNs, &s);
  ResetBarometer(p, t, 0, /*hot=*/false, rng, &s);
  std::vector<double> alts, pressures;
  for (int k = 1; k <= 40000; ++k) {
    UpdateBarometer(p, t, k * kTickNs, rng, &s);
    ASSERT_TRUE(s.pipe.output.valid);
    alts.push_back(s.pipe.output.altitude_m);
    pressures.push_back(s.pipe.output.pressure_pa);
  }
  const double p0 = StandardPressure(alt);
  const double dalt_dp = (PressureAltitude(p0 + 1) - PressureAltitude(p0 - 1)) / 2;  // ≈ -0.083 m/Pa
  const Moments ma = MomentsOf(alts), mp = MomentsOf(pressures);
  EXPECT_NEAR(std::sqrt(mp.var), 2.7, 0.02 * 2.7);
  EXPECT_NEAR(std::sqrt(ma.var), 2.7 * std::abs(dalt_dp), 0.02 * 2.7 * std::abs(dalt_dp));
  EXPECT_NEAR(mp.mean, p0, 4 * 2.7 / std::sqrt(40000.0));
  // AirSim's pressure-altitude formula reads ~0.05 % low; within 0.1 m at 132 m.
  EXPECT_NEAR(ma.mean, alt, 0.1);
  // The standard atmosphere: 101325 Pa at sea level, ~1.2 kPa less 100 m up.
  EXPECT_DOUBLE_EQ(StandardPressure(0), kSeaLevelPressurePa);
  EXPECT_NEAR(StandardPressure(100), 100129, 5);
}

TEST(Barometer, PressureFactorDriftsWithTheGaussMarkovVariance) {
  for (const char* model : {"airsim", "gauss_markov"}) {
    BarometerParams p;
    p.uncorrelated_noise_sigma = 0;
    p.pressure_factor_tau = 2.0;
    p.pressure_factor_sigma = 1e-3;
    p.drift_model = model;
    const SensorTruth t = StaticTruth();
    const double p0 = StandardPressure(t.origin.altitude_m + t.p_W.z());
    std::vector<double> factor;
    for (int k = 0; k < 3000; ++k) {
      Rng rng(9, static_cast<uint64_t>(k));
      BarometerState s;
      InitBarometer(p, kTickNs, &s);
      ResetBarometer(p, t, 0, false, rng, &s);
      for (int i = 1; i <= 500; ++i) UpdateBarometer(p, t, i * kTickNs, rng, &s);  // 10 s = 5 tau
      factor.push_back(s.pipe.output.pressure_pa / p0 - 1);
    }
    const double want = GaussMarkovStationaryVariance(ParseDriftModel(model), 2.0, 1e-3, kTick);
    EXPECT_NEAR(MomentsOf(factor).var, want, 0.12 * want) << model;
  }
  // AirSim's defaults drift little: stationary std 1.7e-3 sigma at 50 Hz (docs/sensors.md).
  const BarometerParams d;
  EXPECT_NEAR(std::sqrt(GaussMarkovStationaryVariance(DriftModel::kAirSim, d.pressure_factor_tau,
                                                      d.pressure_factor_sigma, kTick)) /
                  d.pressure_factor_sigma,
              1.67e-3, 0.01e-3);
}

// ------------------------------------------------------------------- GPS

TEST(Gps, StepInPositionAppearsAfterTheLatencyAndReadingsChangeAtTheUpdateRate) {
  GpsParams p;
  p.update_frequency = 10;  // every 5 ticks
  p.update_latency = 0.2;
  p.startup_delay = 0;
  p.position_noise_scale = 0;
  p.velocity_noise_sigma = 0;
  SensorTruth t = StaticTruth();
  t.p_W = Eigen::Vector3d::Zero();
  Rng rng(1, 1);
  GpsState s;
  InitGps(p, kTickNs, &s);
  ResetGps(p, t, 0, /*hot=*/false, rng, &s);
  GpsReading last = s.pipe.output;
  int changes = 0;
  for (int k = 1; k <= 100; ++k) {  // 2 s
    t.time_s = k * kTick;
    t.p_W.x() = k >= 50 ? 10.0 : 0.0;  // step at t = 1.0 s
    UpdateGps(p, t, k * kTickNs, kTick, rng, &s);
    const GpsReading& r = s.pipe.output;
    if (r.time_s != last.time_s || r.valid != last.valid) {
      ++changes;
      EXPECT_EQ(k % 5, 0) << "the output changes only at 10 Hz sample instants (tick " << k << ")";
    }
    // Before 1.0 + 0.2 s the old position; from then on the 1.0 s sample's.
    EXPECT_EQ(r.p_W.x(), k < 60 ? 0.0 : 10.0) << "tick " << k;
    if (k >= 10 && k % 5 == 0) {
      EXPECT_NEAR(r.time_s, k * kTick - 0.2, 1e-12) << "latency";
    }
    last = r;
  }
  EXPECT_EQ(changes, 19);  // valid from tick 10 (the t = 0 sample), then every 5 ticks
}

TEST(Gps, ColdStartDelayAndEphConvergence) {
  const GpsParams p;  // startup 1 s, latency 0.2 s, eph 100 -> 0.1 with tau 0.9 s
  const SensorTruth t = StaticTruth();
  Rng rng(1, 2);
  GpsState s;
  InitGps(p, kTickNs, &s);
  ResetGps(p, t, 0, false, rng, &s);
  const double a = std::exp(-kTick / p.eph_time_constant);
  for (int k = 1; k <= 400; ++k) {
    UpdateGps(p, t, k * kTickNs, kTick, rng, &s);
    EXPECT_NEAR(s.eph.output, p.eph_final + (p.eph_initial - p.eph_final) * std::pow(a, k), 1e-9);
    if (k < 50) {
      EXPECT_FALSE(s.pipe.output.valid) << "no output before the 1 s startup delay";
    }
    if (k >= 50) {
      EXPECT_TRUE(s.pipe.output.valid);
    }
  }
  // The output at 8 s is the 7.8 s sample: eph = 0.1 + 99.9 e^(-7.8/0.9) ≈ 0.117 m, 3-D fix.
  EXPECT_EQ(s.pipe.output.fix, GpsFix::kFix3D);
  EXPECT_NEAR(s.pipe.output.eph_m, p.eph_final + (p.eph_initial - p.eph_final) * std::pow(a, 390),
              1e-9);
  EXPECT_NEAR(s.pipe.output.eph_m, 0.1172, 1e-4);
}

TEST(Gps, PositionAndVelocityNoiseStdFollowEphEpvAndSigma) {
  GpsParams p;  // hot start: eph = epv = 0.1 m
  p.epv_final = 0.3;
  const SensorTruth t = StaticTruth();
  Rng rng(4, 4);
  GpsState s;
  InitGps(p, kTickNs, &s);
  ResetGps(p, t, 0, /*hot=*/true, rng, &s);
  ASSERT_TRUE(s.pipe.output.valid);
  std::vector<double> e, u, vn;
  for (int k = 1; k <= 30000; ++k) {
    UpdateGps(p, t, k * kTickNs, kTick, rng, &s);
    if (k < 20) continue;
    e.push_back(s.pipe.output.p_W.x() - t.p_W.x());
    u.push_back(s.pipe.output.p_W.z() - t.p_W.z());
    vn.push_back(s.pipe.output.v_W.y() - t.v_W.y());
  }
  EXPECT_NEAR(std::sqrt(MomentsOf(e).var), 0.1, 0.002);
  EXPECT_NEAR(std::sqrt(MomentsOf(u).var), 0.3, 0.006);
  EXPECT_NEAR(std::sqrt(MomentsOf(vn).var), 0.05, 0.001);
  EXPECT_NEAR(MomentsOf(e).mean, 0.0, 4 * 0.1 / std::sqrt(30000.0));
}

TEST(Gps, GeodeticFromEnu) {
  GeoPoint o{47.641468, -122.140165, 122};
  const GeoPoint g0 = EnuToGeodetic(Eigen::Vector3d::Zero(), o);
  EXPECT_EQ(g0.latitude_deg, o.latitude_deg);
  EXPECT_EQ(g0.altitude_m, 122);
  // 1 km north: +1000 / R rad of latitude; 1 km east: longitude grows by 1000 / (R cos lat).
  const GeoPoint n = EnuToGeodetic(Eigen::Vector3d(0, 1000, 5), o);
  EXPECT_NEAR(n.latitude_deg - o.latitude_deg, 1000 / kEarthRadiusM * 180 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(n.longitude_deg, o.longitude_deg, 1e-9);
  EXPECT_EQ(n.altitude_m, 127);
  const GeoPoint e = EnuToGeodetic(Eigen::Vector3d(1000, 0, 0), o);
  EXPECT_NEAR(e.longitude_deg - o.longitude_deg,
              1000 / (kEarthRadiusM * std::cos(o.latitude_deg * std::numbers::pi / 180)) * 180 /
                  std::numbers::pi,
              1e-7);
}

// ------------------------------------------------------------------- magnetometer

TEST(Magnetometer, BodyFieldRotatesWithYaw) {
  const MagnetometerParams p;
  SensorTruth t = StaticTruth();
  const Eigen::Vector3d B(p.field_gauss[0], p.field_gauss[1], p.field_gauss[2]);
  for (double yaw : {0.0, 0.5, 1.5, -2.0, 3.0}) {
    t.q_WB = math::QuatFromEuler(0, 0, yaw);
    const Eigen::Vector3d f = TrueMagnetometer(p, t).field_B;
    // Yawing the body by psi turns the field by -psi in the body frame.
    EXPECT_NEAR(f.x(), std::cos(yaw) * B.x() + std::sin(yaw) * B.y(), 1e-12);
    EXPECT_NEAR(f.y(), -std::sin(yaw) * B.x() + std::cos(yaw) * B.y(), 1e-12);
    EXPECT_NEAR(f.z(), B.z(), 1e-12);
    // Heading from the horizontal field: atan2(-f.y, f.x) = yaw - heading of B.
    EXPECT_NEAR(math::WrapAngle(std::atan2(-f.y(), f.x()) + std::atan2(B.y(), B.x())),
                math::WrapAngle(yaw), 1e-9);
  }
}

TEST(Magnetometer, NoiseStdAndBiasWithinItsRange) {
  MagnetometerParams p;
  p.noise_bias = 0.02;
  const SensorTruth t = StaticTruth();
  const Eigen::Vector3d truth = TrueMagnetometer(p, t).field_B;
  Rng rng(2, 3);
  MagnetometerState s;
  InitMagnetometer(p, kTickNs, &s);
  ResetMagnetometer(p, t, 0, false, rng, &s);
  EXPECT_LE(s.bias.cwiseAbs().maxCoeff(), 0.02);
  EXPECT_GT(s.bias.cwiseAbs().maxCoeff(), 0.0);
  std::vector<double> x;
  for (int k = 1; k <= 30000; ++k) {
    UpdateMagnetometer(p, t, k * kTickNs, rng, &s);
    x.push_back(s.pipe.output.field_B.x() - truth.x());
  }
  const Moments m = MomentsOf(x);
  EXPECT_NEAR(std::sqrt(m.var), 0.005, 0.0001);
  EXPECT_NEAR(m.mean, s.bias.x(), 4 * 0.005 / std::sqrt(30000.0));
}

// ------------------------------------------------------------------- in the World

physics::Scene EmptyScene() {
  MapConfig c;
  c.name = "empty";
  return BuildMap(c);
}

World FlyingWorld(int drones, const SensorSettings& sensors, uint64_t seed = 1,
                  ThreadPool* pool = nullptr, bool configure = true) {
  World w(EmptyScene(), physics::PhysicsParams{}, seed, pool);
  for (int i = 0; i < drones; ++i) {
    w.AddDrone(physics::GenericQuad(), control::CascadeParams{},
               physics::HoveringState(physics::GenericQuad(), Eigen::Vector3d(3.0 * i, 0, 5), 0.3 * i));
  }
  if (configure) w.ConfigureSensors(sensors);
  for (int i = 0; i < drones; ++i) {
    w.SetVelocityYawRate(i, Eigen::Vector3d(1.0, -0.5 * i, 0.3), 0.4);
  }
  return w;
}

TEST(WorldSensors, NoiseOffGivesGroundTruthBitForBit) {
  World w = FlyingWorld(2, AllOn(/*noise=*/false));
  const MagnetometerParams mp;
  const Eigen::Vector3d B(mp.field_gauss[0], mp.field_gauss[1], mp.field_gauss[2]);
  for (int k = 0; k < 150; ++k) {
    std::vector<Eigen::Vector3d> v0;
    for (int i = 0; i < 2; ++i) v0.push_back(w.state(i).v_WB);
    w.Step(1);
    for (int i = 0; i < 2; ++i) {
      const physics::QuadrotorState& x = w.state(i);
      const ImuReading& imu = w.ReadImu(i);
      ASSERT_TRUE(imu.valid);
      EXPECT_EQ(imu.time_s, w.time_s());
      EXPECT_EQ(imu.angular_velocity_B, x.w_WB_B);
      EXPECT_EQ(imu.orientation.coeffs(), x.q_WB.coeffs());
      const Eigen::Vector3d a = (x.v_WB - v0[i]) / w.tick_s();
      EXPECT_EQ(imu.linear_acceleration_B, SpecificForce_B(x.q_WB, a, physics::GenericQuad().gravity));
      const GpsReading& gps = w.ReadGps(i);
      ASSERT_TRUE(gps.valid);
      EXPECT_EQ(gps.p_W, x.p_WB);
      EXPECT_EQ(gps.v_W, x.v_WB);
      EXPECT_EQ(gps.geo.altitude_m, x.p_WB.z());
      EXPECT_EQ(w.ReadBarometer(i).altitude_m, 0.0 + x.p_WB.z());
      EXPECT_EQ(w.ReadMagnetometer(i).field_B, Eigen::Vector3d(x.q_WB.conjugate() * B));
    }
  }
  // In hover-ish flight the accelerometer reads about +g along z_B.
  EXPECT_NEAR(w.ReadImu(0).linear_acceleration_B.z(), 9.81, 1.0);
}

TEST(WorldSensors, SensorsDoNotChangeThePhysicsAndAreOffByDefault) {
  World plain = FlyingWorld(2, SensorSettings{});
  World with = FlyingWorld(2, AllOn());
  const uint64_t h0 = plain.StateHash();
  World never_configured = FlyingWorld(2, AllOn(), 1, nullptr, /*configure=*/false);
  EXPECT_EQ(never_configured.StateHash(), h0) << "no sensors: the hash of a world without them";
  EXPECT_NE(with.StateHash(), h0) << "sensor state is part of the hash when enabled";
  plain.Step(100);
  with.Step(100);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(physics::StateHash(plain.state(i)), physics::StateHash(with.state(i)));
  }
  EXPECT_NE(ErrorOf([&] { plain.ReadImu(0); }).find("sensors.imu.enabled"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { plain.ReadGps(0); }).find("sensors.gps.enabled"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { with.ReadGps(5); }).find("out of range"), std::string::npos);
}

TEST(WorldSensors, SameSeedSameReadingsOtherSeedOthers) {
  World a = FlyingWorld(3, AllOn(), 5), b = FlyingWorld(3, AllOn(), 5), c = FlyingWorld(3, AllOn(), 6);
  a.Step(200);
  b.Step(200);
  c.Step(200);
  EXPECT_EQ(a.StateHash(), b.StateHash());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.ReadImu(i).angular_velocity_B, b.ReadImu(i).angular_velocity_B);
    EXPECT_EQ(a.ReadGps(i).p_W, b.ReadGps(i).p_W);
    EXPECT_EQ(a.ReadBarometer(i).altitude_m, b.ReadBarometer(i).altitude_m);
    EXPECT_EQ(a.ReadMagnetometer(i).field_B, b.ReadMagnetometer(i).field_B);
    EXPECT_NE(a.ReadImu(i).angular_velocity_B, c.ReadImu(i).angular_velocity_B);
    EXPECT_NE(a.ReadGps(i).p_W, c.ReadGps(i).p_W);
  }
}

TEST(WorldSensors, AddingADroneDoesNotChangeAnotherDronesNoise) {
  World one = FlyingWorld(1, AllOn(), 3);
  World three = FlyingWorld(3, AllOn(), 3);
  one.set_drone_collisions(false);
  three.set_drone_collisions(false);
  for (int k = 0; k < 100; ++k) {
    one.Step(1);
    three.Step(1);
    ASSERT_EQ(one.ReadImu(0).angular_velocity_B, three.ReadImu(0).angular_velocity_B);
    ASSERT_EQ(one.ReadImu(0).linear_acceleration_B, three.ReadImu(0).linear_acceleration_B);
    ASSERT_EQ(one.ReadBarometer(0).pressure_pa, three.ReadBarometer(0).pressure_pa);
    ASSERT_EQ(one.ReadGps(0).p_W, three.ReadGps(0).p_W);
    ASSERT_EQ(one.ReadMagnetometer(0).field_B, three.ReadMagnetometer(0).field_B);
  }
}

TEST(WorldSensors, TwoDronesHaveIndependentStreams) {
  // Two drones resting on the ground in the same attitude: the same truth, their gyro noise
  // must not be correlated.
  World w(EmptyScene(), physics::PhysicsParams{}, 1);
  for (int i = 0; i < 2; ++i) {
    w.AddDrone(physics::GenericQuad(), control::CascadeParams{},
               physics::RestingState(physics::GenericQuad(), w.scene(), 5.0 * i, 0, 0));
  }
  SensorSettings s;
  s.imu.enabled = true;
  s.imu.gyro_bias_stability = 0;
  w.ConfigureSensors(s);
  double sxy = 0, sxx = 0, syy = 0;
  for (int k = 0; k < 4000; ++k) {
    w.Step(1);
    ASSERT_EQ(w.state(0).w_WB_B, w.state(1).w_WB_B);
    const double x = w.ReadImu(0).angular_velocity_B.x(), y = w.ReadImu(1).angular_velocity_B.x();
    sxy += x * y;
    sxx += x * x;
    syy += y * y;
  }
  EXPECT_LT(std::abs(sxy / std::sqrt(sxx * syy)), 0.06);  // 4000 samples: |rho| ~ 0.016
  // At rest the accelerometer measures +g up (normal force), within its noise.
  EXPECT_NEAR(w.ReadImu(0).linear_acceleration_B.z(), 9.81, 0.1);
}

TEST(WorldSensors, BitIdenticalForAnyThreadCount) {
  ThreadPool pool(2);
  World one = FlyingWorld(8, AllOn(), 2);
  World two = FlyingWorld(8, AllOn(), 2, &pool);
  one.Step(150);
  two.Step(150);
  EXPECT_EQ(one.StateHash(), two.StateHash());
  for (int i = 0; i < 8; ++i) EXPECT_EQ(one.ReadGps(i).p_W, two.ReadGps(i).p_W);
}

TEST(WorldSensors, SnapshotRestoreReproducesReadings) {
  World w = FlyingWorld(2, AllOn(), 4);
  w.Step(60);
  const WorldSnapshot snap = w.Snapshot();
  w.Step(40);
  const uint64_t h = w.StateHash();
  const GpsReading gps = w.ReadGps(1);
  const ImuReading imu = w.ReadImu(1);
  const double alt = w.ReadBarometer(0).altitude_m;
  w.Restore(snap);
  w.Step(40);
  EXPECT_EQ(w.StateHash(), h);
  EXPECT_EQ(w.ReadGps(1).p_W, gps.p_W);
  EXPECT_EQ(w.ReadGps(1).time_s, gps.time_s);
  EXPECT_EQ(w.ReadImu(1).angular_velocity_B, imu.angular_velocity_B);
  EXPECT_EQ(w.ReadBarometer(0).altitude_m, alt);
  // A snapshot of a world without sensors turns them off again.
  World plain = FlyingWorld(2, SensorSettings{});
  w.Restore(plain.Snapshot());
  EXPECT_FALSE(w.sensor_settings().any_enabled());
  EXPECT_EQ(w.StateHash(), plain.StateHash());
}

TEST(WorldSensors, TeleportFlushesTheDelayLine) {
  SensorSettings s;
  s.gps.enabled = true;
  World w = FlyingWorld(1, s);
  w.ResetSensors(0, 9, /*hot=*/true);
  ASSERT_TRUE(w.ReadGps(0).valid) << "a hot start has a fix at once";
  EXPECT_EQ(w.ReadGps(0).eph_m, s.gps.eph_final);
  w.Step(30);
  const Eigen::Vector3d far(50, 40, 10);
  w.PlaceDrone(0, far, 0.0, /*airborne=*/true);
  EXPECT_LT((w.ReadGps(0).p_W - far).norm(), 1.0) << "re-sampled at the new place";
  for (int k = 0; k < 15; ++k) {  // through the 0.2 s latency: nothing from before the jump
    w.Step(1);
    EXPECT_LT((w.ReadGps(0).p_W - far).norm(), 1.0) << "tick " << k;
  }
}

TEST(WorldSensors, SettingsTurnSensorsOn) {
  WorldSettings ws;
  ws.map.name = "empty";
  ws.vehicles[0].start_m = {0, 0, 2};
  ws.sensors.barometer.enabled = true;
  World w(ws);
  ASSERT_TRUE(w.sensor_settings().barometer.enabled);
  w.Step(5);
  EXPECT_TRUE(w.ReadBarometer(0).valid);
  EXPECT_NEAR(w.ReadBarometer(0).altitude_m, 2.0, 1.5);
  EXPECT_THROW(w.ReadImu(0), Error);
}


TEST(WorldSensors, StepReadsResetsAndTeleportsAllocateNothing) {
  SensorSettings s = AllOn();
  s.gps.update_latency = 0.5;
  s.barometer.update_latency = 0.1;
  World w = FlyingWorld(3, s);
  w.Step(5);
  const int64_t before = counterswarm::testing::AllocationCount();
  double sum = 0;
  for (int k = 0; k < 200; ++k) {
    w.Step(1);
    sum += w.ReadImu(k % 3).angular_velocity_B.x() + w.ReadGps(k % 3).p_W.x() +
           w.ReadBarometer(k % 3).altitude_m + w.ReadMagnetometer(k % 3).field_B.x();
    if (k % 50 == 0) w.ResetSensors(k % 3, static_cast<uint64_t>(k), k % 100 == 0);
    if (k % 70 == 0) w.PlaceDrone(1, Eigen::Vector3d(3, 1, 5), 0.5, true);
    (void)w.StateHash();
  }
  EXPECT_EQ(counterswarm::testing::AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
  const int64_t b2 = counterswarm::testing::AllocationCount();
  { World tmp = FlyingWorld(1, s); }
  EXPECT_GT(counterswarm::testing::AllocationCount() - b2, 5) << "the counter counts";
}

}  // namespace
}  // namespace counterswarm::world::sensors
