// Three-axis magnetometer, as AirSim's MagnetometerSimple (AirLib/include/sensors/
// magnetometer/MagnetometerSimple.hpp) with its constant reference source: at each sample
// (sample_pipeline.h)
//     field_B = R_WB^T B_W * scale_factor + n * noise_sigma + bias,
// B_W = field_gauss (ENU, gauss), n ~ N(0, I), bias per axis uniform in ±noise_bias, drawn
// once at reset (AirSim: at construction). Simplification: AirSim's default reference is
// its dipole model evaluated at the vehicle's geopoint; here the field is one constant
// vector (AirSim's constant "Seattle" field by default), so it does not change as the drone
// moves — over a counterswarm map (hundreds of metres) the dipole field changes by < 1e-4.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "counterswarm/common/rng.h"
#include "counterswarm/world/sensors/sample_pipeline.h"
#include "counterswarm/world/sensors/sensor_params.h"
#include "counterswarm/world/sensors/sensor_truth.h"

namespace counterswarm::world::sensors {

/// AirSim's getMagnetometerData.
struct MagnetometerReading {
  double time_s = 0.0;                                // s, when sampled
  Eigen::Vector3d field_B = Eigen::Vector3d::Zero();  // gauss, body frame FLU
  bool valid = false;
};

struct MagnetometerState {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  // gauss
  SamplePipeline<MagnetometerReading> pipe;
};

/// The ideal magnetometer: R_WB^T field_gauss.
MagnetometerReading TrueMagnetometer(const MagnetometerParams& params, const SensorTruth& truth);
void InitMagnetometer(const MagnetometerParams& params, int64_t tick_ns, MagnetometerState* state);
/// Draws the bias, then AirSim's reset (or a hot start: output valid at once).
void ResetMagnetometer(const MagnetometerParams& params, const SensorTruth& truth, int64_t now_ns,
                       bool hot, Rng& rng, MagnetometerState* state);
void UpdateMagnetometer(const MagnetometerParams& params, const SensorTruth& truth,
                        int64_t now_ns, Rng& rng, MagnetometerState* state);
void FlushMagnetometer(const MagnetometerParams& params, const SensorTruth& truth, int64_t now_ns,
                       Rng& rng, MagnetometerState* state);

}  // namespace counterswarm::world::sensors
