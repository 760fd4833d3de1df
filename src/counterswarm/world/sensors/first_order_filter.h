// First-order low-pass filter with zero-order-hold discretisation, as AirSim's
// (AirLib/include/common/FirstOrderFilter.hpp):
//     y <- a y + (1 - a) u,   a = exp(-dt / tau).
// The GPS's eph/epv converge from their initial to their final values through it.
#pragma once

#include <cmath>

namespace counterswarm::world::sensors {

struct FirstOrderFilter {
  double input = 0.0;   // u, held
  double output = 0.0;  // y

  /// AirSim's reset: input and output set to the initial values.
  void Reset(double initial_input, double initial_output) {
    input = initial_input;
    output = initial_output;
  }
  /// One update over dt seconds with time constant tau_s.
  void Step(double tau_s, double dt_s) {
    const double a = std::exp(-dt_s / tau_s);
    output = output * a + input * (1.0 - a);
  }
};

}  // namespace counterswarm::world::sensors
