#include "counterswarm/world/sensors/barometer.h"

#include <cmath>

namespace counterswarm::world::sensors {

namespace {

// EarthUtils::getStandardTemperature, K, of geopotential height h in km.
double StandardTemperature(double h) {
  if (h <= 11) return 288.15 - 6.5 * h;
  if (h <= 20) return 216.65;
  if (h <= 32) return 196.65 + h;
  if (h <= 47) return 228.65 + 2.8 * (h - 32);
  if (h <= 51) return 270.65;
  if (h <= 71) return 270.65 - 2.8 * (h - 51);
  if (h <= 84.85) return 214.65 - 2 * (h - 71);
  return 3;
}

// BarometerSimple::getOutputInternal.
BarometerReading Sample(const BarometerParams& p, const SensorTruth& truth, int64_t now_ns,
                        Rng& rng, BarometerState* s) {
  const double altitude = truth.origin.altitude_m + truth.p_W.z();
  double pressure = StandardPressure(altitude);
  StepGaussMarkov(ParseDriftModel(p.drift_model), p.pressure_factor_tau, p.pressure_factor_sigma,
                  static_cast<double>(now_ns - s->drift_last_ns) * 1e-9, rng, &s->pressure_factor);
  s->drift_last_ns = now_ns;
  pressure += pressure * s->pressure_factor.x;
  pressure += rng.Normal() * p.uncorrelated_noise_sigma;
  BarometerReading r;
  r.time_s = truth.time_s;
  r.pressure_pa = pressure - kSeaLevelPressurePa + p.qnh * 100.0;
  r.altitude_m = PressureAltitude(pressure);
  r.qnh_hpa = p.qnh;
  r.valid = true;
  return r;
}

}  // namespace

double StandardPressure(double altitude_m) {
  constexpr double radius_km = kEarthRadiusM / 1000.0;
  const double a_km = altitude_m / 1000.0;
  const double h = radius_km * a_km / (radius_km + a_km);  // getGeopotential
  const double t = StandardTemperature(h);
  if (h <= 11) return kSeaLevelPressurePa * std::pow(288.15 / t, -5.255877);
  if (h <= 20) return 22632.06 * std::exp(-0.1577 * (h - 11));
  if (h <= 32) return 5474.889 * std::pow(216.65 / t, 34.16319);
  if (h <= 47) return 868.0187 * std::pow(228.65 / t, 12.2011);
  if (h <= 51) return 110.9063 * std::exp(-0.1262 * (h - 47));
  if (h <= 71) return 66.93887 * std::pow(270.65 / t, -12.2011);
  if (h <= 84.85) return 3.956420 * std::pow(214.65 / t, -17.0816);
  return 1e-3;
}

double PressureAltitude(double pressure_pa) {
  return (1.0 - std::pow(pressure_pa / kSeaLevelPressurePa, 0.190284)) * 145366.45 * 0.3048;
}

BarometerReading TrueBarometer(const BarometerParams& p, const SensorTruth& truth) {
  BarometerReading r;
  r.time_s = truth.time_s;
  r.altitude_m = truth.origin.altitude_m + truth.p_W.z();
  r.pressure_pa = StandardPressure(r.altitude_m) + (p.qnh * 100.0 - kSeaLevelPressurePa);
  r.qnh_hpa = p.qnh;
  r.valid = true;
  return r;
}

void InitBarometer(const BarometerParams& params, int64_t tick_ns, BarometerState* state) {
  state->pipe.Init(params.update_latency, tick_ns);
}

void ResetBarometer(const BarometerParams& p, const SensorTruth& truth, int64_t now_ns, bool hot,
                    Rng& rng, BarometerState* s) {
  s->pressure_factor.x = 0.0;  // GaussianMarkov initial_output 0
  s->drift_last_ns = now_ns;
  const BarometerReading first = Sample(p, truth, now_ns, rng, s);
  if (hot) {
    s->pipe.ResetHot(now_ns, p.update_frequency, first);
  } else {
    s->pipe.ResetCold(now_ns, p.update_frequency, p.startup_delay, first);
  }
}

void UpdateBarometer(const BarometerParams& p, const SensorTruth& truth, int64_t now_ns, Rng& rng,
                     BarometerState* s) {
  s->pipe.Update(now_ns, [&] { return Sample(p, truth, now_ns, rng, s); });
}

void FlushBarometer(const BarometerParams& p, const SensorTruth& truth, int64_t now_ns, Rng& rng,
                    BarometerState* s) {
  const BarometerReading r = Sample(p, truth, now_ns, rng, s);
  s->pipe.Flush(now_ns, r, s->pipe.output.valid);
}

}  // namespace counterswarm::world::sensors
