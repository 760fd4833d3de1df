// The world: one static scene and any number of drones, each a quadrotor (physics/) flown
// by its own SimpleFlight-style cascade (control/). This is the drone API of counterswarm
// (what AirSim's MultirotorClient offers), with the RL helpers on top: random spawns inside
// regions, snapshot/restore of the whole world, and stepping a fixed number of ticks.
//
// Time. The world advances in 50 Hz control ticks (PhysicsParams::tick_s(), 10 x 2 ms
// substeps by default); inside a tick each drone runs control::StepControlledTick (cascade
// and physics at the substep rate). Commands are sticky: a drone keeps pursuing its last
// command until it gets a new one.
//
// Layout (DESIGN.md §3, data-oriented): per-drone arrays (airframe params, quadrotor
// state, cascade params and state, command) indexed by drone id 0..n-1; drones are never
// erased (a crashed drone stays in the arrays with its sticky `crashed` flag).
//
// Determinism. Drones do not interact inside a tick (drone-drone overlap is checked after
// the tick, in index order), so Step() may run drones on a ThreadPool: each drone's
// trajectory depends only on its own data, and results are bit-identical for any thread
// count. All randomness (spawns) comes from one Rng seeded by the world seed.
//
// Events. Step() clears events() and appends, in tick order and drone order within a tick:
//   crash         the physics reported an impact above crash_speed_mps on the ground or a
//                 box (impact_speed_mps, box index or -1 for ground), or two drones' collision
//                 spheres overlap (other_drone set; reported once per contact onset)
//   out_of_bounds the drone left the world bounds (physics flags it crashed)
//   landed        the drone came to rest on the ground or a box top after being airborne
//   contact       the drone touched a box below crash_speed_mps (box index, normal impact
//                 speed; once per contact onset, so a drone pinned against a box leaves one)
//
// Sensors (docs/sensors.md). Each drone may carry AirSim's IMU, GPS, barometer and
// magnetometer (world/sensors/, settings [sensors]; all off by default, and then the world
// does no sensor work and its StateHash is what it was without them). They are updated
// once per tick inside the per-drone step, after the physics, from the drone's ground truth
// (the accelerometer from the mean acceleration over the tick, (v_end - v_start) / tick);
// each sensor has its own Rng stream seeded from (world seed, drone id, sensor), so results
// stay bit-identical for any thread count and a drone's noise does not depend on the other
// drones. ReadImu / ReadGps / ReadBarometer / ReadMagnetometer are AirSim's getImuData,
// getGpsData, getBarometerData, getMagnetometerData; Sense() stays the ground truth.
// Teleports (PlaceDrone, SetDroneState, SpawnInRegions) flush the sensors' delay lines and
// re-sample them at the new state (biases, drift and GPS convergence are kept);
// ResetSensors is AirSim's sensor reset (cold) or a converged start (hot).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "counterswarm/common/rng.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/common/uniform_grid.h"
#include "counterswarm/control/cascade.h"
#include "counterswarm/physics/dynamics.h"
#include "counterswarm/physics/quadrotor.h"
#include "counterswarm/physics/scene.h"
#include "counterswarm/world/camera.h"
#include "counterswarm/world/sensors/sensor_suite.h"
#include "counterswarm/world/settings.h"

namespace counterswarm::world {

/// One event of a Step() call.
struct WorldEvent {
  enum class Kind { kCrash, kOutOfBounds, kLanded, kContact };
  Kind kind = Kind::kCrash;
  int drone = 0;                  // drone id
  int64_t tick = 0;               // world tick at the end of which it happened
  double time_s = 0.0;            // s, world time at the end of that tick
  double impact_speed_mps = 0.0;  // m/s, normal impact speed (crash); relative speed (drones)
  int box_index = -1;             // box hit (crash on a box); -1 otherwise
  int other_drone = -1;           // the other drone of a drone-drone crash; -1 otherwise
};

/// Config name of an event kind: "crash", "out_of_bounds", "landed", "contact".
const char* EventKindName(WorldEvent::Kind kind);

/// The latest collision of a drone (AirSim's CollisionInfo): box touches, crashes on the
/// ground or a box, leaving the bounds, and drone-drone overlaps. Resting on the ground
/// (and gentle ground touches) do not count. Cleared by PlaceDrone / spawns.
struct CollisionInfo {
  bool has_collided = false;      // any collision since the last placement
  bool crash = false;             // the latest one was a crash (fast impact, drone, bounds)
  int64_t tick = -1;              // world tick of the latest collision
  double time_s = 0.0;            // s, world time of the latest collision
  double impact_speed_mps = 0.0;  // m/s, normal (or relative, for drones) impact speed
  int box_index = -1;             // box touched/hit, -1 if none
  int other_drone = -1;           // other drone, -1 if none
};

/// What a drone senses about itself (ground truth, like AirSim's getMultirotorState).
struct DroneSensors {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  // m, position (ENU)
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();  // m/s, velocity (ENU)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // attitude, w-first
  Eigen::Vector3d euler_rpy = Eigen::Vector3d::Zero();  // rad, roll, pitch, yaw (Z-Y-X)
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();  // rad/s, body rates (FLU)
  std::array<double, physics::kNumRotors> motor = {0, 0, 0, 0};      // motor outputs, [0, 1]
  std::array<double, physics::kNumRotors> rotor_rpm = {0, 0, 0, 0};  // rev/min (see docs/world.md)
  bool landed = false;   // resting on the ground or a box top
  bool crashed = false;  // a crash happened since the last reset (sticky)
  bool invalid = false;  // the state hit NaN/Inf and is frozen
  CollisionInfo collision;  // the latest collision
  double time_s = 0.0;   // s, simulated time of this drone
};

/// An axis-aligned spawn region with a heading range.
struct SpawnRegion {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();  // m; z at/below ground: spawn resting
  double yaw_min_rad = -3.14159265358979323846;     // rad
  double yaw_max_rad = 3.14159265358979323846;      // rad
};

/// Everything that changes in a world: Restore() returns the world to it exactly.
struct WorldSnapshot {
  std::vector<physics::QuadrotorParams> airframes;
  std::vector<control::CascadeParams> cascade_params;
  std::vector<physics::QuadrotorState> states;
  std::vector<control::CascadeState> cascades;
  std::vector<control::Command> commands;
  std::vector<uint32_t> seqs;
  std::vector<uint8_t> touching;
  std::vector<CollisionInfo> collisions;
  std::vector<std::string> names;
  Rng rng;
  int64_t tick = 0;
  std::vector<uint8_t> box_touching;
  sensors::SensorSettings sensor_settings;
  std::vector<sensors::DroneSensorState> sensor_states;  // empty when no sensor is enabled
};

class World {
 public:
  /// An empty world (no drones) on `scene`. `pool` (may be null: single-threaded) is borrowed.
  World(physics::Scene scene, physics::PhysicsParams physics, uint64_t seed,
        ThreadPool* pool = nullptr);
  /// The world of a settings file: map, physics, and one drone per vehicle (airframes loaded
  /// by name; start on the ground when start z <= ground, else hovering). Throws Error.
  explicit World(const WorldSettings& settings, ThreadPool* pool = nullptr);

  /// Adds a drone; returns its id. The cascade starts in hover at the given state.
  int AddDrone(const physics::QuadrotorParams& airframe, const control::CascadeParams& cascade,
               const physics::QuadrotorState& state, std::string name = "");

  int num_drones() const { return static_cast<int>(states_.size()); }
  const physics::Scene& scene() const { return scene_; }
  const physics::PhysicsParams& physics() const { return physics_; }
  int64_t tick() const { return tick_; }
  double time_s() const { return static_cast<double>(tick_) * physics_.tick_s(); }
  double tick_s() const { return physics_.tick_s(); }
  /// Uses `pool` (may be null) for subsequent Step() calls.
  void set_thread_pool(ThreadPool* pool) { pool_ = pool; }
  /// Enables drone-drone overlap crash events (default on).
  void set_drone_collisions(bool on) { drone_collisions_ = on; }
  /// Throws Error naming the first two drones (in id order) whose collision spheres overlap
  /// now, when drone collisions are on: they would "crash" into each other on the next
  /// tick. `counterswarm fly` (RunFly) checks the starts of its settings with it; a world
  /// built from settings and then re-placed (SpawnInRegions) need not.
  void CheckNoDroneOverlaps();

  /// Advances every drone by `ticks` control ticks. Clears and refills events().
  void Step(int ticks = 1);
  /// Events of the last Step() call.
  const std::vector<WorldEvent>& events() const { return events_; }

  // --- Commands (sticky until replaced). The typed setters start a NEW command each call
  // (they re-anchor hover/yaw-hold points); SetCommand stores `cmd` as given (its seq too).
  // Arguments are validated (control::ValidateCommand): NaN/Inf or out-of-range values
  // throw Error and leave the previous command in place.
  void SetCommand(int drone, const control::Command& cmd);
  void SetMotors(int drone, double u0, double u1, double u2, double u3);
  void SetAttitudeThrottle(int drone, double roll_rad, double pitch_rad, double yaw_rad,
                           double throttle);
  void SetRatesThrottle(int drone, double roll_rate, double pitch_rate, double yaw_rate,
                        double throttle);
  /// World velocity with the heading held at yaw_rad ("headless").
  void SetVelocityHeadless(int drone, const Eigen::Vector3d& v_W, double yaw_rad);
  /// World velocity while turning at yaw_rate_radps.
  void SetVelocityYawRate(int drone, const Eigen::Vector3d& v_W, double yaw_rate_radps);
  /// Move to p_W at most speed_mps fast (<= 0: cascade default), keeping the heading.
  void MoveTo(int drone, const Eigen::Vector3d& p_W, double speed_mps);
  /// Move to p_W while turning to (and holding) heading yaw_rad.
  void MoveToWithYaw(int drone, const Eigen::Vector3d& p_W, double speed_mps, double yaw_rad);
  void SetAltitude(int drone, double z_m);
  void RotateToYaw(int drone, double yaw_rad);
  void Hover(int drone);
  /// Climbs to the drone's cascade takeoff_height_m (settings [control]); see
  /// set_takeoff_height.
  void Takeoff(int drone);
  void Land(int drone);
  /// Per-drone take-off height, m above the take-off point.
  void set_takeoff_height(int drone, double height_m);
  const control::Command& command(int drone) const { return commands_[Check(drone)]; }
  /// Whether the drone's current command has finished (control::CommandDone).
  bool CommandDone(int drone) const;

  // --- Sensing.
  /// Ground truth (AirSim's getMultirotorState).
  DroneSensors Sense(int drone) const;

  // --- On-board sensors (docs/sensors.md). The latest output of each; a reading with
  // valid == false has no sample yet (GPS startup delay, latency). Each throws Error when
  // that sensor is not enabled (sensor_settings()).
  const sensors::ImuReading& ReadImu(int drone) const;
  const sensors::GpsReading& ReadGps(int drone) const;
  const sensors::BarometerReading& ReadBarometer(int drone) const;
  const sensors::MagnetometerReading& ReadMagnetometer(int drone) const;
  /// Sets the sensors of every drone (validates; throws Error) and resets them all (cold
  /// start, streams seeded from the world seed). Allocates.
  void ConfigureSensors(const sensors::SensorSettings& settings);
  const sensors::SensorSettings& sensor_settings() const { return sensor_settings_; }
  /// AirSim's reset of one drone's sensors now, with streams seeded from (seed, drone,
  /// sensor): `hot` = false is a cold start (GPS from eph_initial, startup delays), true a
  /// converged one (every output valid at once). No-op without sensors. Allocates nothing.
  void ResetSensors(int drone, uint64_t seed, bool hot = false);
  const physics::QuadrotorState& state(int drone) const { return states_[Check(drone)]; }
  const physics::QuadrotorParams& airframe(int drone) const { return airframes_[Check(drone)]; }
  const std::string& name(int drone) const { return names_[Check(drone)]; }
  /// Renders drone `drone`'s camera (other drones appear as spheres of their collision
  /// radius with id SegDroneId(j); the drone itself is not drawn).
  void RenderCamera(int drone, const CameraConfig& camera, CameraImage* out) const;

  // --- Placement and RL helpers.
  /// Teleports a drone: resting on the surface below (x, y) if `airborne` is false, else
  /// hovering at p_W; heading yaw_rad. Clears its crash flag, cascade and command (hover).
  void PlaceDrone(int drone, const Eigen::Vector3d& p_W, double yaw_rad, bool airborne);
  /// Teleports a drone into an arbitrary state (pose, velocity, attitude, body rates, motor
  /// outputs, landed flag), e.g. an RL env's random start: the state is taken as given
  /// except that q_WB is renormalised, the crashed/invalid flags are cleared and the
  /// drone's time_s is kept. Like PlaceDrone it clears the cascade, the command (hover) and
  /// the collision info. Throws Error on non-finite fields, a zero quaternion or motor
  /// outputs outside [0, 1]. Allocates nothing.
  void SetDroneState(int drone, const physics::QuadrotorState& state);
  /// Places drones `drone_ids` (all drones when empty) at uniform random poses: drone k of
  /// the list in regions[k % regions.size()], at least min_separation_m from every drone
  /// placed before it and clear of boxes. Throws Error when a drone cannot be placed.
  void SpawnInRegions(std::span<const SpawnRegion> regions, double min_separation_m = 1.0,
                      std::span<const int> drone_ids = {});
  /// Captures / restores every mutable part of the world (drone count included).
  WorldSnapshot Snapshot() const;
  void Restore(const WorldSnapshot& snapshot);
  /// Hash of the states of every drone, the tick and the RNG, and of the sensors when any
  /// is enabled (bit patterns; for determinism tests and replay divergence checks).
  uint64_t StateHash() const;
  Rng& rng() { return rng_; }

 private:
  int Check(int drone) const;
  void SetNewCommand(int drone, control::Command cmd);
  sensors::SensorTruth TruthOf(int drone, const Eigen::Vector3d& a_W, double time_s) const;
  int64_t tick_ns() const { return sensors::ToNanos(physics_.tick_s()); }
  void FlushDroneSensors(int drone);
  void StepDrones(int64_t begin, int64_t end);
  void DetectDroneOverlaps(double now);

  physics::Scene scene_;
  physics::PhysicsParams physics_;
  ThreadPool* pool_ = nullptr;
  bool drone_collisions_ = true;
  uint64_t seed_ = 0;
  Rng rng_;
  int64_t tick_ = 0;
  // Per drone (index = drone id).
  std::vector<physics::QuadrotorParams> airframes_;
  std::vector<control::CascadeParams> cascade_params_;
  std::vector<physics::QuadrotorState> states_;
  std::vector<control::CascadeState> cascades_;
  std::vector<control::Command> commands_;
  std::vector<uint32_t> seqs_;          // last seq handed out by the typed setters
  std::vector<uint8_t> touching_;       // overlapping another drone at the end of last tick
  std::vector<uint8_t> box_touching_;   // touching a box (below crash speed) in the last tick
  std::vector<CollisionInfo> collisions_;  // latest collision per drone
  std::vector<std::string> names_;
  sensors::SensorSettings sensor_settings_;      // all sensors off by default
  bool sensors_on_ = false;                      // sensor_settings_.any_enabled()
  std::vector<sensors::DroneSensorState> sensor_states_;  // per drone when sensors_on_
  // Scratch of one tick (allocated in AddDrone, not in Step).
  std::vector<physics::ContactEvent> tick_events_;
  std::vector<uint8_t> was_landed_;
  std::vector<double> overlap_xy_;       // horizontal positions for the overlap grid
  std::vector<uint8_t> overlap_finite_;  // position finite (in the overlap grid)
  UniformGrid2<double> overlap_grid_;
  std::vector<WorldEvent> events_;
};

}  // namespace counterswarm::world
