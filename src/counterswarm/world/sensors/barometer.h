// Barometric altimeter, as AirSim's BarometerSimple (AirLib/include/sensors/barometer/
// BarometerSimple.hpp). At each sample (sample_pipeline.h):
//     P  = StandardPressure(altitude)                 altitude = origin_altitude_m + z
//     k  <- Gauss-Markov(pressure_factor_tau, pressure_factor_sigma), dt since the last sample
//     P  = P + P k + n * uncorrelated_noise_sigma     (drift, then white noise)
//     pressure = P - 101325 + 100 qnh                 Pa
//     altitude = (1 - (P / 101325)^0.190284) * 145366.45 * 0.3048   m (pressure altitude)
// The pressure-altitude formula is not the exact inverse of the standard atmosphere: at
// small heights it reads about 0.05 % of the altitude low, as AirSim's does.
#pragma once

#include <cstdint>

#include "counterswarm/common/rng.h"
#include "counterswarm/world/sensors/gauss_markov.h"
#include "counterswarm/world/sensors/sample_pipeline.h"
#include "counterswarm/world/sensors/sensor_params.h"
#include "counterswarm/world/sensors/sensor_truth.h"

namespace counterswarm::world::sensors {

/// AirSim's getBarometerData.
struct BarometerReading {
  double time_s = 0.0;      // s, when sampled
  double altitude_m = 0.0;  // m above sea level (pressure altitude)
  double pressure_pa = 0.0; // Pa (QNH-adjusted)
  double qnh_hpa = 0.0;     // hPa, the setting used
  bool valid = false;
};

struct BarometerState {
  GaussMarkovState pressure_factor;
  int64_t drift_last_ns = 0;  // last update of the pressure factor
  SamplePipeline<BarometerReading> pipe;
};

/// International standard atmosphere pressure at `altitude_m` above sea level, Pa (AirSim's
/// EarthUtils::getStandardPressure: geopotential height, piecewise temperature).
double StandardPressure(double altitude_m);
/// AirSim's pressure-altitude formula, m.
double PressureAltitude(double pressure_pa);

/// The ideal barometer: altitude = origin + z exactly, pressure = StandardPressure(altitude)
/// shifted by the QNH setting.
BarometerReading TrueBarometer(const BarometerParams& params, const SensorTruth& truth);
void InitBarometer(const BarometerParams& params, int64_t tick_ns, BarometerState* state);
/// AirSim's reset (drift factor 0, startup delay) or a hot start (output valid at once).
void ResetBarometer(const BarometerParams& params, const SensorTruth& truth, int64_t now_ns,
                    bool hot, Rng& rng, BarometerState* state);
void UpdateBarometer(const BarometerParams& params, const SensorTruth& truth, int64_t now_ns,
                     Rng& rng, BarometerState* state);
void FlushBarometer(const BarometerParams& params, const SensorTruth& truth, int64_t now_ns,
                    Rng& rng, BarometerState* state);

}  // namespace counterswarm::world::sensors
