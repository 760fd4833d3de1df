#include "counterswarm/world/world.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "counterswarm/common/check.h"
#include "counterswarm/math/rotations.h"
#include "counterswarm/physics/airframe.h"
#include "counterswarm/world/maps.h"

namespace counterswarm::world {

const char* EventKindName(WorldEvent::Kind kind) {
  switch (kind) {
    case WorldEvent::Kind::kCrash: return "crash";
    case WorldEvent::Kind::kOutOfBounds: return "out_of_bounds";
    case WorldEvent::Kind::kLanded: return "landed";
    case WorldEvent::Kind::kContact: return "contact";
  }
  return "unknown";
}

World::World(physics::Scene scene, physics::PhysicsParams physics, uint64_t seed,
             ThreadPool* pool)
    : scene_(std::move(scene)),
      physics_(physics),
      pool_(pool),
      seed_(seed),
      rng_(seed, /*stream=*/0x3031D) {
  physics_.Validate();
}

World::World(const WorldSettings& settings, ThreadPool* pool)
    : World(BuildMap(settings.map), settings.physics, settings.seed, pool) {
  settings.Validate();
  drone_collisions_ = settings.drone_collisions;
  std::map<std::string, physics::QuadrotorParams> airframes;  // each file loaded once
  for (const auto& v : settings.vehicles) {
    auto it = airframes.find(v.airframe);
    if (it == airframes.end()) {
      it = airframes.emplace(v.airframe, physics::LoadAirframeByName(v.airframe)).first;
    }
    const int id = AddDrone(it->second, settings.control, physics::QuadrotorState{}, v.name);
    const Eigen::Vector3d p(v.start_m[0], v.start_m[1], v.start_m[2]);
    // A start inside an obstacle or outside the bounds is a settings error, not a crash.
    const double r = it->second.collision_radius_m;
    Eigen::Vector3d probe = p;
    probe.z() = std::max(p.z(), scene_.ground_z + r);
    for (size_t b = 0; b < scene_.boxes.size(); ++b) {
      const physics::Box& box = scene_.boxes[b];
      const Eigen::Vector3d d = (box.min_W - probe).cwiseMax(probe - box.max_W).cwiseMax(0.0);
      ThrowUnless(d.norm() >= r,
                  "vehicle '{}' starts at ({}, {}, {}), within its collision radius {} m of box {} "
                  "([{}, {}, {}]..[{}, {}, {}]); move it (blocks keep map.clear_radius_m = {} m "
                  "around the origin free) or use fewer drones / a smaller fly.spacing_m",
                  v.name, p.x(), p.y(), p.z(), r, b, box.min_W.x(), box.min_W.y(), box.min_W.z(),
                  box.max_W.x(), box.max_W.y(), box.max_W.z(), settings.map.clear_radius_m);
    }
    for (int a = 0; a < 3; ++a) {
      const bool off = scene_.bounds_min_W[a] == scene_.bounds_max_W[a];
      ThrowUnless(off || (p[a] >= scene_.bounds_min_W[a] && p[a] <= scene_.bounds_max_W[a]),
                  "vehicle '{}' starts at ({}, {}, {}), outside the world bounds (map.bounds_min_m, "
                  "map.bounds_max_m)",
                  v.name, p.x(), p.y(), p.z());
    }
    PlaceDrone(id, p, v.start_yaw_deg * std::numbers::pi / 180.0,
               /*airborne=*/p.z() > scene_.ground_z + 1e-9);
  }
  if (settings.sensors.any_enabled()) ConfigureSensors(settings.sensors);
}

void World::CheckNoDroneOverlaps() {
  // The first pair in id order is named; the grid keeps this O(N).
  const int n = num_drones();
  if (!drone_collisions_ || n < 2) return;
  double r_max = 0;
  for (int i = 0; i < n; ++i) {
    overlap_xy_[2 * i] = states_[i].p_WB.x();
    overlap_xy_[2 * i + 1] = states_[i].p_WB.y();
    overlap_finite_[i] = states_[i].p_WB.allFinite() ? 1 : 0;
    r_max = std::max(r_max, airframes_[i].collision_radius_m);
  }
  if (!(r_max > 0)) return;
  overlap_grid_.Reserve(n, 2 * r_max);
  overlap_grid_.Build(&overlap_xy_[0], &overlap_xy_[1], overlap_finite_.data(), n, /*stride=*/2);
  for (int i = 0; i < n; ++i) {
    if (!overlap_finite_[i]) continue;
    const Eigen::Vector3d& pi = states_[i].p_WB;
    const double ri = airframes_[i].collision_radius_m;
    int first = -1;
    overlap_grid_.ForEachCandidate(pi.x(), pi.y(), ri + r_max, [&](int j, double, double) {
      if (j <= i || (first >= 0 && j > first)) return;
      const double r = ri + airframes_[j].collision_radius_m;
      if ((pi - states_[j].p_WB).squaredNorm() < r * r) first = j;
    });
    if (first < 0) continue;
    throw Error(fmt::format(
        "vehicles '{}' and '{}' start {:.3g} m apart: their collision spheres overlap (radii "
        "{:.3g} + {:.3g} m), so they would crash into each other at t = 0; move them apart "
        "(with --drones: a larger fly.spacing_m)",
        names_[i], names_[first], (pi - states_[first].p_WB).norm(), ri,
        airframes_[first].collision_radius_m));
  }
}

int World::AddDrone(const physics::QuadrotorParams& airframe,
                    const control::CascadeParams& cascade, const physics::QuadrotorState& state,
                    std::string name) {
  cascade.Validate();
  const int id = num_drones();
  airframes_.push_back(airframe);
  cascade_params_.push_back(cascade);
  states_.push_back(state);
  cascades_.emplace_back();
  control::ResetCascade(&cascades_.back());
  commands_.push_back(control::Command::Hover());
  seqs_.push_back(0);
  touching_.push_back(0);
  box_touching_.push_back(0);
  collisions_.emplace_back();
  names_.push_back(name.empty() ? "drone" + std::to_string(id) : std::move(name));
  tick_events_.resize(states_.size());
  was_landed_.resize(states_.size());
  overlap_xy_.resize(2 * states_.size());
  overlap_finite_.resize(states_.size());
  events_.reserve(4 * states_.size());
  if (sensors_on_) {
    sensor_states_.emplace_back();
    sensors::InitSensors(sensor_settings_, tick_ns(), &sensor_states_.back());
    sensors::ResetSensors(sensor_settings_, TruthOf(id, Eigen::Vector3d::Zero(), time_s()),
                          tick_ * tick_ns(), seed_, id, /*hot=*/false, &sensor_states_.back());
  }
  return id;
}

int World::Check(int drone) const {
  ThrowUnless(drone >= 0 && drone < num_drones(), "drone id {} out of range [0, {})", drone,
              num_drones());
  return drone;
}

// ---------------------------------------------------------------------------- stepping

void World::StepDrones(int64_t begin, int64_t end) {
  // The sensors of a drone are updated right after its physics, in the same (possibly
  // parallel) loop: they read only that drone's state and own streams.
  const double dt = physics_.tick_s();
  const double t_end = static_cast<double>(tick_ + 1) * dt;  // == time_s() after the tick
  const int64_t now_ns = (tick_ + 1) * tick_ns();
  for (int64_t i = begin; i < end; ++i) {
    tick_events_[i] = physics::ContactEvent{};
    const Eigen::Vector3d v0 = states_[i].v_WB;
    control::StepControlledTick(cascade_params_[i], &cascades_[i], commands_[i], airframes_[i],
                                scene_, physics_, &states_[i], &tick_events_[i]);
    if (sensors_on_) {
      const Eigen::Vector3d a_W = (states_[i].v_WB - v0) / dt;
      sensors::UpdateSensors(sensor_settings_, TruthOf(static_cast<int>(i), a_W, t_end), now_ns,
                             dt, &sensor_states_[i]);
    }
  }
}

void World::Step(int ticks) {
  ThrowUnless(ticks >= 0, "World::Step: ticks must be >= 0, got {}", ticks);
  events_.clear();
  const int64_t n = num_drones();
  for (int t = 0; t < ticks; ++t) {
    for (int64_t i = 0; i < n; ++i) was_landed_[i] = states_[i].landed;
    if (pool_ != nullptr && pool_->num_threads() > 1 && n > 1) {
      pool_->ParallelFor(n, [this](int64_t b, int64_t e) { StepDrones(b, e); });
    } else {
      StepDrones(0, n);
    }
    ++tick_;
    const double now = time_s();
    // Physics events, in drone order.
    for (int64_t i = 0; i < n; ++i) {
      const physics::ContactEvent& ce = tick_events_[i];
      WorldEvent e;
      e.drone = static_cast<int>(i);
      e.tick = tick_;
      e.time_s = now;
      if (ce.kind == physics::ContactEvent::Kind::kBoxTouch ||
          ce.kind == physics::ContactEvent::Kind::kCrash ||
          ce.kind == physics::ContactEvent::Kind::kOutOfBounds) {
        CollisionInfo& c = collisions_[i];
        c.has_collided = true;
        c.crash = ce.kind != physics::ContactEvent::Kind::kBoxTouch;
        c.tick = tick_;
        c.time_s = now;
        c.impact_speed_mps = ce.impact_speed_mps;
        c.box_index = ce.box_index;
        c.other_drone = -1;
      }
      if (ce.kind == physics::ContactEvent::Kind::kCrash) {
        e.kind = WorldEvent::Kind::kCrash;
        e.impact_speed_mps = ce.impact_speed_mps;
        e.box_index = ce.box_index;
        events_.push_back(e);
      } else if (ce.kind == physics::ContactEvent::Kind::kOutOfBounds) {
        e.kind = WorldEvent::Kind::kOutOfBounds;
        e.impact_speed_mps = ce.impact_speed_mps;
        events_.push_back(e);
      }
      // A gentle box touch is no crash but is recorded, once per contact onset.
      const bool box_touch = ce.kind == physics::ContactEvent::Kind::kBoxTouch;
      if (box_touch && !box_touching_[i]) {
        e.kind = WorldEvent::Kind::kContact;
        e.impact_speed_mps = ce.impact_speed_mps;
        e.box_index = ce.box_index;
        events_.push_back(e);
      }
      box_touching_[i] = box_touch ? 1 : 0;
      if (states_[i].landed && !was_landed_[i]) {
        e.kind = WorldEvent::Kind::kLanded;
        e.impact_speed_mps = 0.0;
        e.box_index = -1;
        events_.push_back(e);
      }
    }
    if (drone_collisions_ && n > 1) DetectDroneOverlaps(now);
  }
}

// Drone-drone overlaps (collision spheres), once per contact onset, in drone order. The
// uniform grid over the horizontal positions (cells of the largest contact distance) makes
// this O(N) instead of O(N^2); the 3-D distance decides. A drone whose position is not
// finite overlaps nothing.
void World::DetectDroneOverlaps(double now) {
  const int n = num_drones();
  double r_max = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = states_[i].p_WB;
    overlap_xy_[2 * i] = p.x();
    overlap_xy_[2 * i + 1] = p.y();
    overlap_finite_[i] = p.allFinite() ? 1 : 0;
    r_max = std::max(r_max, airframes_[i].collision_radius_m);
  }
  if (!(r_max > 0)) return;
  overlap_grid_.Reserve(n, 2 * r_max);
  overlap_grid_.Build(&overlap_xy_[0], &overlap_xy_[1], overlap_finite_.data(), n, /*stride=*/2);
  for (int i = 0; i < n; ++i) {
    int first = -1;  // the overlapping drone with the lowest id is reported
    if (overlap_finite_[i]) {
      const Eigen::Vector3d& pi = states_[i].p_WB;
      const double ri = airframes_[i].collision_radius_m;
      overlap_grid_.ForEachCandidate(pi.x(), pi.y(), ri + r_max, [&](int j, double, double) {
        if (j == i || (first >= 0 && j > first)) return;
        const double r = ri + airframes_[j].collision_radius_m;
        if ((pi - states_[j].p_WB).squaredNorm() < r * r) first = j;
      });
    }
    if (first >= 0 && !touching_[i]) {
      WorldEvent e;
      e.kind = WorldEvent::Kind::kCrash;
      e.drone = i;
      e.tick = tick_;
      e.time_s = now;
      e.other_drone = first;
      e.impact_speed_mps = (states_[i].v_WB - states_[first].v_WB).norm();
      events_.push_back(e);
      states_[i].crashed = true;
      collisions_[i] = {true, true, tick_, now, e.impact_speed_mps, -1, first};
    }
    touching_[i] = first >= 0 ? 1 : 0;
  }
}

// ---------------------------------------------------------------------------- commands

void World::SetCommand(int drone, const control::Command& cmd) {
  Check(drone);
  control::ValidateCommand(cmd);
  commands_[drone] = cmd;
}

void World::SetNewCommand(int drone, control::Command cmd) {
  Check(drone);
  control::ValidateCommand(cmd);
  cmd.seq = ++seqs_[drone];
  commands_[drone] = cmd;
}

void World::SetMotors(int drone, double u0, double u1, double u2, double u3) {
  SetNewCommand(drone, control::Command::Motors(u0, u1, u2, u3));
}
void World::SetAttitudeThrottle(int drone, double roll, double pitch, double yaw, double thr) {
  SetNewCommand(drone, control::Command::Attitude(roll, pitch, yaw, thr));
}
void World::SetRatesThrottle(int drone, double p, double q, double r, double thr) {
  SetNewCommand(drone, control::Command::Rates(p, q, r, thr));
}
void World::SetVelocityHeadless(int drone, const Eigen::Vector3d& v_W, double yaw_rad) {
  SetNewCommand(drone, control::Command::VelocityHeadless(v_W, yaw_rad));
}
void World::SetVelocityYawRate(int drone, const Eigen::Vector3d& v_W, double yaw_rate) {
  SetNewCommand(drone, control::Command::VelocityYawRate(v_W, yaw_rate));
}
void World::MoveTo(int drone, const Eigen::Vector3d& p_W, double speed_mps) {
  SetNewCommand(drone, control::Command::MoveTo(p_W, speed_mps));
}
void World::MoveToWithYaw(int drone, const Eigen::Vector3d& p_W, double speed_mps,
                          double yaw_rad) {
  control::Command cmd = control::Command::MoveTo(p_W, speed_mps);
  cmd.yaw_mode = control::YawMode::kAngle;
  cmd.yaw_rad = yaw_rad;
  SetNewCommand(drone, cmd);
}
void World::SetAltitude(int drone, double z_m) {
  SetNewCommand(drone, control::Command::Altitude(z_m));
}
void World::RotateToYaw(int drone, double yaw_rad) {
  SetNewCommand(drone, control::Command::RotateToYaw(yaw_rad));
}
void World::Hover(int drone) { SetNewCommand(drone, control::Command::Hover()); }
void World::Takeoff(int drone) { SetNewCommand(drone, control::Command::Takeoff()); }
void World::Land(int drone) { SetNewCommand(drone, control::Command::Land()); }

void World::set_takeoff_height(int drone, double height_m) {
  Check(drone);
  ThrowUnless(std::isfinite(height_m) && height_m > 0, "take-off height must be > 0 m, got {}",
              height_m);
  cascade_params_[drone].takeoff_height_m = height_m;
}

bool World::CommandDone(int drone) const {
  Check(drone);
  return control::CommandDone(cascade_params_[drone], cascades_[drone], commands_[drone],
                              states_[drone]);
}

// ---------------------------------------------------------------------------- sensing

DroneSensors World::Sense(int drone) const {
  const physics::QuadrotorState& x = states_[Check(drone)];
  const physics::QuadrotorParams& a = airframes_[drone];
  DroneSensors s;
  s.p_WB = x.p_WB;
  s.v_WB = x.v_WB;
  s.q_WB = x.q_WB;
  s.euler_rpy = math::EulerFromQuat(x.q_WB);
  s.w_WB_B = x.w_WB_B;
  s.motor = x.motor;
  for (int r = 0; r < physics::kNumRotors; ++r) {
    // Thrust goes with rpm^2, so rpm = max_rpm * sqrt(thrust fraction) for both models.
    const double f = std::max(0.0, physics::ThrustFraction(a.thrust_model, x.motor[r]));
    s.rotor_rpm[r] = a.rotors[r].max_rpm * std::sqrt(f);
  }
  s.landed = x.landed;
  s.crashed = x.crashed;
  s.invalid = x.invalid;
  s.collision = collisions_[drone];
  s.time_s = x.time_s;
  return s;
}

// ---------------------------------------------------------------------------- sensors

sensors::SensorTruth World::TruthOf(int drone, const Eigen::Vector3d& a_W, double time_s) const {
  const physics::QuadrotorState& x = states_[drone];
  sensors::SensorTruth t;
  t.time_s = time_s;
  t.p_W = x.p_WB;
  t.v_W = x.v_WB;
  t.a_W = a_W;
  t.q_WB = x.q_WB;
  t.w_B = x.w_WB_B;
  t.gravity = airframes_[drone].gravity;
  t.origin.latitude_deg = sensor_settings_.origin_latitude_deg;
  t.origin.longitude_deg = sensor_settings_.origin_longitude_deg;
  t.origin.altitude_m = physics_.origin_altitude_m;
  return t;
}

void World::ConfigureSensors(const sensors::SensorSettings& settings) {
  settings.Validate();
  sensor_settings_ = settings;
  sensors_on_ = settings.any_enabled();
  sensor_states_.clear();
  if (!sensors_on_) return;
  sensor_states_.resize(states_.size());
  for (int i = 0; i < num_drones(); ++i) {
    sensors::InitSensors(sensor_settings_, tick_ns(), &sensor_states_[i]);
    sensors::ResetSensors(sensor_settings_, TruthOf(i, Eigen::Vector3d::Zero(), time_s()),
                          tick_ * tick_ns(), seed_, i, /*hot=*/false, &sensor_states_[i]);
  }
}

void World::ResetSensors(int drone, uint64_t seed, bool hot) {
  Check(drone);
  if (!sensors_on_) return;
  sensors::ResetSensors(sensor_settings_, TruthOf(drone, Eigen::Vector3d::Zero(), time_s()),
                        tick_ * tick_ns(), seed, drone, hot, &sensor_states_[drone]);
}

void World::FlushDroneSensors(int drone) {
  if (!sensors_on_) return;
  sensors::FlushSensors(sensor_settings_, TruthOf(drone, Eigen::Vector3d::Zero(), time_s()),
                        tick_ * tick_ns(), &sensor_states_[drone]);
}

const sensors::ImuReading& World::ReadImu(int drone) const {
  Check(drone);
  ThrowUnless(sensor_settings_.imu.enabled, "ReadImu: the IMU is not enabled (sensors.imu.enabled)");
  return sensor_states_[drone].imu.output;
}

const sensors::GpsReading& World::ReadGps(int drone) const {
  Check(drone);
  ThrowUnless(sensor_settings_.gps.enabled, "ReadGps: the GPS is not enabled (sensors.gps.enabled)");
  return sensor_states_[drone].gps.pipe.output;
}

const sensors::BarometerReading& World::ReadBarometer(int drone) const {
  Check(drone);
  ThrowUnless(sensor_settings_.barometer.enabled,
              "ReadBarometer: the barometer is not enabled (sensors.barometer.enabled)");
  return sensor_states_[drone].baro.pipe.output;
}

const sensors::MagnetometerReading& World::ReadMagnetometer(int drone) const {
  Check(drone);
  ThrowUnless(sensor_settings_.magnetometer.enabled,
              "ReadMagnetometer: the magnetometer is not enabled (sensors.magnetometer.enabled)");
  return sensor_states_[drone].mag.pipe.output;
}

void World::RenderCamera(int drone, const CameraConfig& camera, CameraImage* out) const {
  Check(drone);
  camera.Validate();
  std::vector<RaySphere> spheres;
  spheres.reserve(states_.size());
  for (int j = 0; j < num_drones(); ++j) {
    if (j == drone) continue;
    spheres.push_back({states_[j].p_WB, airframes_[j].collision_radius_m, SegDroneId(j)});
  }
  world::RenderCamera(camera, scene_, spheres, states_[drone].p_WB, states_[drone].q_WB, out);
}

// ---------------------------------------------------------------------------- placement

void World::PlaceDrone(int drone, const Eigen::Vector3d& p_W, double yaw_rad, bool airborne) {
  Check(drone);
  ThrowUnless(p_W.allFinite() && std::isfinite(yaw_rad), "PlaceDrone: non-finite pose");
  const double t = states_[drone].time_s;
  states_[drone] = airborne ? physics::HoveringState(airframes_[drone], p_W, yaw_rad)
                            : physics::RestingState(airframes_[drone], scene_, p_W.x(), p_W.y(),
                                                    yaw_rad);
  states_[drone].time_s = t;
  control::ResetCascade(&cascades_[drone]);
  commands_[drone] = control::Command::Hover();
  commands_[drone].seq = ++seqs_[drone];
  touching_[drone] = 0;
  box_touching_[drone] = 0;
  collisions_[drone] = CollisionInfo{};
  FlushDroneSensors(drone);
}

void World::SetDroneState(int drone, const physics::QuadrotorState& state) {
  Check(drone);
  ThrowUnless(state.p_WB.allFinite() && state.v_WB.allFinite() && state.w_WB_B.allFinite() &&
                  state.q_WB.coeffs().allFinite() && state.q_WB.norm() > 1e-9,
              "SetDroneState: non-finite state or zero quaternion");
  for (int r = 0; r < physics::kNumRotors; ++r) {
    ThrowUnless(state.motor[r] >= 0 && state.motor[r] <= 1,
                "SetDroneState: motor output {} must be in [0, 1], got {}", r, state.motor[r]);
  }
  const double t = states_[drone].time_s;
  states_[drone] = state;
  states_[drone].q_WB.normalize();
  states_[drone].crashed = false;
  states_[drone].invalid = false;
  states_[drone].time_s = t;
  control::ResetCascade(&cascades_[drone]);
  commands_[drone] = control::Command::Hover();
  commands_[drone].seq = ++seqs_[drone];
  touching_[drone] = 0;
  box_touching_[drone] = 0;
  collisions_[drone] = CollisionInfo{};
  FlushDroneSensors(drone);
}

namespace {

double DistanceToBox(const physics::Box& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = (b.min_W - p).cwiseMax(p - b.max_W).cwiseMax(0.0);
  return d.norm();
}

}  // namespace

void World::SpawnInRegions(std::span<const SpawnRegion> regions, double min_separation_m,
                           std::span<const int> drone_ids) {
  ThrowUnless(!regions.empty(), "SpawnInRegions: no regions given");
  for (const auto& r : regions) {
    ThrowUnless(r.min_W.allFinite() && r.max_W.allFinite() && (r.min_W.array() <= r.max_W.array()).all(),
                "SpawnInRegions: region min must be <= max per axis");
    ThrowUnless(r.yaw_min_rad <= r.yaw_max_rad, "SpawnInRegions: yaw_min_rad > yaw_max_rad");
  }
  std::vector<int> ids(drone_ids.begin(), drone_ids.end());
  if (ids.empty()) {
    for (int i = 0; i < num_drones(); ++i) ids.push_back(i);
  }
  std::vector<Eigen::Vector3d> placed;
  placed.reserve(ids.size());
  constexpr int kMaxTries = 1000;
  for (size_t k = 0; k < ids.size(); ++k) {
    const int id = Check(ids[k]);
    const SpawnRegion& r = regions[k % regions.size()];
    const bool airborne = r.min_W.z() > scene_.ground_z + 1e-9;
    bool ok = false;
    for (int attempt = 0; attempt < kMaxTries && !ok; ++attempt) {
      const Eigen::Vector3d p(rng_.Uniform(r.min_W.x(), r.max_W.x()),
                              rng_.Uniform(r.min_W.y(), r.max_W.y()),
                              rng_.Uniform(r.min_W.z(), r.max_W.z()));
      const double yaw = rng_.Uniform(r.yaw_min_rad, r.yaw_max_rad);
      Eigen::Vector3d check = p;
      if (!airborne) check.z() = scene_.ground_z + airframes_[id].collision_radius_m;
      ok = true;
      for (const auto& q : placed) {
        if ((q - check).norm() < min_separation_m) ok = false;
      }
      for (const auto& b : scene_.boxes) {
        if (ok && DistanceToBox(b, check) < airframes_[id].collision_radius_m) ok = false;
      }
      if (ok) {
        PlaceDrone(id, p, yaw, airborne);
        placed.push_back(states_[id].p_WB);
      }
    }
    ThrowUnless(ok,
                "SpawnInRegions: could not place drone {} in its region after {} tries (region "
                "too small for min_separation_m {} or filled by boxes)",
                id, kMaxTries, min_separation_m);
  }
}

WorldSnapshot World::Snapshot() const {
  return {airframes_, cascade_params_, states_, cascades_, commands_, seqs_, touching_,
          collisions_, names_, rng_, tick_, box_touching_, sensor_settings_, sensor_states_};
}

void World::Restore(const WorldSnapshot& s) {
  const size_t n = s.states.size();
  ThrowUnless(s.airframes.size() == n && s.cascade_params.size() == n && s.cascades.size() == n &&
                  s.commands.size() == n && s.seqs.size() == n && s.touching.size() == n &&
                  s.collisions.size() == n && s.names.size() == n && s.box_touching.size() == n &&
                  s.sensor_states.size() == (s.sensor_settings.any_enabled() ? n : 0),
              "World::Restore: inconsistent snapshot");
  airframes_ = s.airframes;
  cascade_params_ = s.cascade_params;
  states_ = s.states;
  cascades_ = s.cascades;
  commands_ = s.commands;
  seqs_ = s.seqs;
  touching_ = s.touching;
  box_touching_ = s.box_touching;
  collisions_ = s.collisions;
  names_ = s.names;
  rng_ = s.rng;
  tick_ = s.tick;
  sensor_settings_ = s.sensor_settings;
  sensors_on_ = s.sensor_settings.any_enabled();
  sensor_states_ = s.sensor_states;
  tick_events_.assign(n, physics::ContactEvent{});
  was_landed_.assign(n, 0);
  overlap_xy_.assign(2 * n, 0.0);
  overlap_finite_.assign(n, 0);
  events_.clear();
}

uint64_t World::StateHash() const {
  uint64_t h = HashCombine(0x5EED, static_cast<uint64_t>(tick_));
  h = HashCombine(h, rng_.StateHash());
  for (const auto& x : states_) h = HashCombine(h, physics::StateHash(x));
  if (sensors_on_) {
    for (const auto& x : sensor_states_) h = HashCombine(h, sensors::HashSensors(sensor_settings_, x));
  }
  return h;
}

}  // namespace counterswarm::world
