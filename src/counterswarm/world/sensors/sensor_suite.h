// The sensors of one drone together: their states, their random streams, and the per-tick
// update the World runs (world.h "Sensors"). Each sensor has its own Rng stream seeded from
// (seed, drone id, sensor), so adding a drone or enabling another sensor does not change
// any other stream, and a drone's readings depend only on its own trajectory (the World
// may update drones on a thread pool: bit-identical for any thread count).
#pragma once

#include <cstdint>

#include "counterswarm/common/rng.h"
#include "counterswarm/world/sensors/barometer.h"
#include "counterswarm/world/sensors/gps.h"
#include "counterswarm/world/sensors/imu.h"
#include "counterswarm/world/sensors/magnetometer.h"
#include "counterswarm/world/sensors/sensor_params.h"
#include "counterswarm/world/sensors/sensor_truth.h"

namespace counterswarm::world::sensors {

/// Which sensor (the stream index of its Rng).
enum class SensorKind : int { kImu = 0, kGps = 1, kBarometer = 2, kMagnetometer = 3 };

/// The Rng stream of sensor `kind` of drone `drone` for seed `seed`.
Rng SensorRng(uint64_t seed, int drone, SensorKind kind);

/// Everything that changes in one drone's sensors.
struct DroneSensorState {
  Rng imu_rng, gps_rng, baro_rng, mag_rng;
  ImuState imu;
  GpsState gps;
  BarometerState baro;
  MagnetometerState mag;
};

/// Sizes the delay lines (allocates; once per drone and settings).
void InitSensors(const SensorSettings& settings, int64_t tick_ns, DroneSensorState* state);
/// Seeds every stream from (seed, drone) and resets every enabled sensor at now_ns: a cold
/// start (AirSim's reset) or a hot start (GPS converged, every output valid at once).
void ResetSensors(const SensorSettings& settings, const SensorTruth& truth, int64_t now_ns,
                  uint64_t seed, int drone, bool hot, DroneSensorState* state);
/// One world tick of dt seconds ending at now_ns. Allocates nothing.
void UpdateSensors(const SensorSettings& settings, const SensorTruth& truth, int64_t now_ns,
                   double dt_s, DroneSensorState* state);
/// After a teleport: pipelines flushed, outputs re-sampled at the new state (biases, drift
/// and GPS convergence kept: the sensors keep running).
void FlushSensors(const SensorSettings& settings, const SensorTruth& truth, int64_t now_ns,
                  DroneSensorState* state);
/// Hash of the state of the enabled sensors (bit patterns).
uint64_t HashSensors(const SensorSettings& settings, const DroneSensorState& state);

}  // namespace counterswarm::world::sensors
