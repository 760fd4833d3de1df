// First-order Gauss-Markov process, as AirSim's (AirLib/include/common/GaussianMarkov.hpp),
// and the textbook form. Plain state + free functions (no clock: the caller passes dt).
//
// AirSim's update (kAirSim) is
//     x <- a x + (1 - a) sigma n,   a = exp(-dt / tau),  n ~ N(0, 1),
// whose stationary variance is sigma² (1 - a) / (1 + a) ≈ sigma² dt / (2 tau) for dt << tau
// (much smaller than sigma²: with the barometer's defaults at 50 Hz the drift's std is
// 1.7e-3 sigma). The textbook first-order Gauss-Markov process (kGaussMarkov),
//     x <- a x + sigma sqrt(1 - a²) n,
// has stationary variance sigma² for any dt, which is what the AirSim barometer's params
// comment ("~10 m variance per hour") describes.
#pragma once

#include <cmath>

#include "counterswarm/common/rng.h"
#include "counterswarm/world/sensors/sensor_params.h"

namespace counterswarm::world::sensors {

/// The process value (the model is tau, sigma and the form, held by the caller's params).
struct GaussMarkovState {
  double x = 0.0;
};

/// One update over dt seconds (dt >= 0); draws one normal from `rng`.
inline void StepGaussMarkov(DriftModel form, double tau_s, double sigma, double dt_s, Rng& rng,
                            GaussMarkovState* s) {
  const double a = std::exp(-dt_s / tau_s);
  const double n = rng.Normal();
  if (form == DriftModel::kAirSim) {
    s->x = a * s->x + (1.0 - a) * n * sigma;
  } else {
    s->x = a * s->x + sigma * std::sqrt(1.0 - a * a) * n;
  }
}

/// Stationary variance of the process for updates every dt seconds.
inline double GaussMarkovStationaryVariance(DriftModel form, double tau_s, double sigma,
                                            double dt_s) {
  const double a = std::exp(-dt_s / tau_s);
  return form == DriftModel::kAirSim ? sigma * sigma * (1.0 - a) / (1.0 + a) : sigma * sigma;
}

}  // namespace counterswarm::world::sensors
