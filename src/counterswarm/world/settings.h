// World settings: the TOML file that describes a world and its vehicles (AirSim's
// settings.json, as a strict, documented TOML). Every key has a default, so an empty file
// (or none) gives the blocks map with one generic quad at the origin:
//
//   seed = 1                      # world RNG (spawns); the map has its own map.seed
//   threads = 1                   # drones stepped in parallel on this many threads
//   drone_collisions = true       # sphere-overlap drone-drone crash events
//   [map]      ...                # world/maps.h: name, seed, num_blocks, sizes, bounds
//   [physics]  ...                # physics/dynamics.h PhysicsParams: substep, wind, ...
//   [control]  ...                # control/cascade.h CascadeParams: gains, limits
//   [sensors]  ...                # world/sensors/sensor_params.h: IMU, GPS, barometer,
//                                 # magnetometer (AirSim's models; all off by default)
//   [[vehicles]]
//   name = "drone0"
//   airframe = "generic_quad"     # data/airframes/<name>.toml
//   start_m = [0.0, 0.0, 0.0]     # z at or below the ground: resting on it; above: hovering
//   start_yaw_deg = 0.0
//   [vehicles.camera] ...         # world/camera.h CameraConfig
//
// Loading is strict (common/config.h): an unknown key or a wrong type is an error naming
// the file, the key and its line. docs/world.md lists every key with its default.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "counterswarm/control/cascade.h"
#include "counterswarm/physics/dynamics.h"
#include "counterswarm/world/camera.h"
#include "counterswarm/world/maps.h"
#include "counterswarm/world/sensors/sensor_params.h"

namespace counterswarm::world {

/// One vehicle of the settings file ([[vehicles]]).
struct VehicleSettings {
  std::string name = "drone0";            // label in replays and summaries
  std::string airframe = "generic_quad";  // data/airframes/<airframe>.toml
  std::array<double, 3> start_m = {0.0, 0.0, 0.0};  // m, start position (ENU)
  double start_yaw_deg = 0.0;             // deg, start heading (CCW from +x)
  CameraConfig camera;                    // on-board camera

  template <class V>
  void Visit(V& v) {
    v("name", name);
    v("airframe", airframe);
    v("start_m", start_m);
    v("start_yaw_deg", start_yaw_deg);
    v.Section("camera", camera);
  }
  void Validate() const;
};

/// The whole settings file.
struct WorldSettings {
  uint64_t seed = 1;              // world RNG seed (random spawns)
  int threads = 1;                // threads stepping drones (results identical for any count)
  bool drone_collisions = true;   // report drone-drone sphere overlaps as crashes
  MapConfig map;
  physics::PhysicsParams physics;
  control::CascadeParams control;
  sensors::SensorSettings sensors;  // every vehicle carries these (docs/sensors.md)
  std::vector<VehicleSettings> vehicles = {VehicleSettings{}};

  template <class V>
  void Visit(V& v) {
    v("seed", seed);
    v("threads", threads);
    v("drone_collisions", drone_collisions);
    v.Section("map", map);
    v.Section("physics", physics);
    v.Section("control", control);
    v.Section("sensors", sensors);
    v.List("vehicles", vehicles);
  }
  /// Validates every section; vehicle errors name the vehicle index.
  void Validate() const;
};

/// Loads settings from a TOML file with "key=value" overrides on top (strict; throws Error
/// naming file, key and line, range errors of Validate() included: world/config_file.h).
WorldSettings LoadWorldSettings(const std::filesystem::path& path,
                                const std::vector<std::string>& overrides = {});

}  // namespace counterswarm::world
