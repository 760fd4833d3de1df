#include "counterswarm/world/fly_session.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/io/replay.h"
#include "counterswarm/world/config_file.h"
#include "counterswarm/world/mission_runner.h"
#include "counterswarm/world/world.h"

namespace counterswarm::world {

void FlyOptions::Validate() const {
  ThrowUnless(max_time_s > 0 && max_time_s <= 36000, "fly.max_time_s must be in (0, 36000] s, got {}",
              max_time_s);
  ThrowUnless(replay_every_ticks >= 1, "fly.replay_every_ticks must be >= 1, got {}",
              replay_every_ticks);
  ThrowUnless(spacing_m > 0, "fly.spacing_m must be > 0, got {}", spacing_m);
  ThrowUnless(camera_every_s >= 0, "fly.camera_every_s must be >= 0, got {}", camera_every_s);
}

void FlyConfig::Validate() const {
  world.Validate();
  fly.Validate();
  mission.Validate();
  ThrowUnless(!world.vehicles.empty(), "the settings list no vehicles ([[vehicles]])");
}

FlyConfig LoadFlyConfig(const std::filesystem::path& path,
                        const std::vector<std::string>& overrides) {
  toml::table t = config::ParseTomlFile(path);
  if (const toml::table* m = t["mission"].as_table(); m != nullptr && !m->contains("steps")) {
    throw Error(fmt::format("{}[mission] has no steps (no [[mission.steps]] tables); leave "
                            "[mission] out to fly the built-in square "
                            "(configs/missions/square.toml)",
                            config::Where(path.string(), m)));
  }
  for (const auto& o : overrides) config::ApplyOverride(&t, o);
  return FromTableLocated<FlyConfig>(t, path.string());
}

FlyConfig FlyConfigFromOverrides(const std::vector<std::string>& overrides) {
  toml::table t;
  for (const auto& o : overrides) config::ApplyOverride(&t, o);
  return FromTableLocated<FlyConfig>(t, "--set");
}

std::vector<std::string> FlyWarnings(const FlyConfig& config) {
  constexpr double kSecondsPerPixel = 0.65e-6;  // docs/world.md "Camera"
  std::vector<std::string> warnings;
  int big = 0, first = -1;
  int64_t pixels = 0;  // of all enabled cameras, per snapshot round
  for (size_t i = 0; i < config.world.vehicles.size(); ++i) {
    const CameraConfig& cam = config.world.vehicles[i].camera;
    if (!cam.enabled) continue;
    const int64_t px = int64_t{cam.width} * cam.height;
    pixels += px;
    if (px > kCameraWarnPixels && big++ == 0) first = static_cast<int>(i);
  }
  if (big == 0) return warnings;
  const CameraConfig& cam = config.world.vehicles[first].camera;
  // Snapshots every camera_every_s until max_time_s, plus one at the end (at most).
  const int64_t rounds =
      config.fly.camera_every_s > 0
          ? static_cast<int64_t>(config.fly.max_time_s / config.fly.camera_every_s) + 1
          : 1;
  warnings.push_back(fmt::format(
      "{} camera(s) above {} pixels per snapshot (vehicles[{}] '{}': {} x {} px): rendering "
      "takes about {:.1f} s per snapshot round, up to {} rounds (fly.camera_every_s = {}, "
      "fly.max_time_s = {}); lower [vehicles.camera] width/height or raise fly.camera_every_s",
      big, kCameraWarnPixels, first, config.world.vehicles[first].name, cam.width, cam.height,
      static_cast<double>(pixels) * kSecondsPerPixel, rounds, config.fly.camera_every_s,
      config.fly.max_time_s));
  return warnings;
}

void MakeDroneRow(WorldSettings* settings, int n, double spacing_m) {
  ThrowUnless(n >= 1 && n <= 10000, "--drones must be in [1, 10000], got {}", n);
  ThrowUnless(!settings->vehicles.empty(), "the settings list no vehicles to copy");
  const VehicleSettings first = settings->vehicles.front();
  settings->vehicles.clear();
  for (int k = 0; k < n; ++k) {
    VehicleSettings v = first;
    v.name = "drone" + std::to_string(k);
    v.start_m[1] = first.start_m[1] + (k - 0.5 * (n - 1)) * spacing_m;
    settings->vehicles.push_back(v);
  }
}

nlohmann::json SceneToJson(const physics::Scene& scene) {
  nlohmann::json boxes = nlohmann::json::array();
  for (const auto& b : scene.boxes) {
    boxes.push_back({{b.min_W.x(), b.min_W.y(), b.min_W.z()}, {b.max_W.x(), b.max_W.y(), b.max_W.z()}});
  }
  return {{"ground_z", scene.ground_z},
          {"has_ground", scene.has_ground},
          {"boxes", boxes},
          {"bounds", {{scene.bounds_min_W.x(), scene.bounds_min_W.y(), scene.bounds_min_W.z()},
                      {scene.bounds_max_W.x(), scene.bounds_max_W.y(), scene.bounds_max_W.z()}}}};
}

std::string HashHex(uint64_t hash) { return fmt::format("0x{:016x}", hash); }

nlohmann::json FlyResult::ToJson() const {
  nlohmann::json j = OutcomeJson();
  j["wall_time_s"] = wall_time_s;
  j["real_time_factor"] = wall_time_s > 0 ? sim_time_s / wall_time_s : 0.0;
  return j;
}

nlohmann::json FlyResult::OutcomeJson() const {
  nlohmann::json ds = nlohmann::json::array();
  for (const auto& d : drones) {
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& o : d.steps) {
      steps.push_back({{"action", o.action},
                       {"result", o.result},
                       {"succeeded", o.succeeded},
                       {"timed_out", o.timed_out},
                       {"start_s", o.start_s},
                       {"end_s", o.end_s}});
    }
    ds.push_back({{"name", d.name},
                  {"distance_m", d.distance_m},
                  {"max_speed_mps", d.max_speed_mps},
                  {"crashes", d.crashes},
                  {"final_position_m", d.final_p_m},
                  {"steps_succeeded", d.steps_succeeded},
                  {"steps_total", d.steps_total},
                  {"completed", d.completed},
                  {"steps", steps}});
  }
  return {{"drones", ds},
          {"sim_time_s", sim_time_s},
          {"ticks", ticks},
          {"state_hash", HashHex(state_hash)},
          {"all_completed", all_completed}};
}

namespace {

nlohmann::json EventJson(const WorldEvent& e, const World& world) {
  nlohmann::json j = {{"type", EventKindName(e.kind)}, {"agent", e.drone}, {"t", e.time_s}};
  if (e.kind != WorldEvent::Kind::kLanded) j["impact_speed"] = e.impact_speed_mps;
  if (e.kind == WorldEvent::Kind::kCrash || e.kind == WorldEvent::Kind::kContact) {
    j["with"] = e.other_drone >= 0 ? "drone" : (e.box_index >= 0 ? "box" : "ground");
    if (e.box_index >= 0) j["box"] = e.box_index;
    if (e.other_drone >= 0) j["other"] = e.other_drone;
  }
  return j;
}

void RecordFrame(const World& world, io::ReplayWriter* w, std::vector<double>* scratch) {
  const int n = world.num_drones();
  w->BeginFrame(world.time_s());
  auto put = [&](const char* name, int dim, auto fill) {
    scratch->assign(static_cast<size_t>(n) * dim, 0.0);
    for (int i = 0; i < n; ++i) fill(world.state(i), scratch->data() + static_cast<size_t>(i) * dim);
    w->Set(name, *scratch);
  };
  put("position", 3, [](const physics::QuadrotorState& x, double* o) {
    o[0] = x.p_WB.x(), o[1] = x.p_WB.y(), o[2] = x.p_WB.z();
  });
  put("orientation", 4, [](const physics::QuadrotorState& x, double* o) {
    o[0] = x.q_WB.w(), o[1] = x.q_WB.x(), o[2] = x.q_WB.y(), o[3] = x.q_WB.z();
  });
  put("velocity", 3, [](const physics::QuadrotorState& x, double* o) {
    o[0] = x.v_WB.x(), o[1] = x.v_WB.y(), o[2] = x.v_WB.z();
  });
  put("motor", 4, [](const physics::QuadrotorState& x, double* o) {
    for (int r = 0; r < 4; ++r) o[r] = x.motor[r];
  });
  put("alive", 1, [](const physics::QuadrotorState& x, double* o) {
    o[0] = (x.crashed || x.invalid) ? 0.0 : 1.0;
  });
  // Enabled sensors (world/sensors, docs/sensors.md): what each drone's sensors report now.
  const sensors::SensorSettings& ss = world.sensor_settings();
  auto put_sensor = [&](const char* name, int dim, auto fill) {
    scratch->assign(static_cast<size_t>(n) * dim, 0.0);
    for (int i = 0; i < n; ++i) fill(i, scratch->data() + static_cast<size_t>(i) * dim);
    w->Set(name, *scratch);
  };
  auto vec3 = [](const Eigen::Vector3d& v, double* o) { o[0] = v.x(), o[1] = v.y(), o[2] = v.z(); };
  if (ss.imu.enabled) {
    put_sensor("imu_gyro", 3, [&](int i, double* o) { vec3(world.ReadImu(i).angular_velocity_B, o); });
    put_sensor("imu_accel", 3, [&](int i, double* o) { vec3(world.ReadImu(i).linear_acceleration_B, o); });
  }
  if (ss.gps.enabled) {
    put_sensor("gps_position", 3, [&](int i, double* o) { vec3(world.ReadGps(i).p_W, o); });
    put_sensor("gps_velocity", 3, [&](int i, double* o) { vec3(world.ReadGps(i).v_W, o); });
    put_sensor("gps_valid", 1, [&](int i, double* o) { o[0] = world.ReadGps(i).valid ? 1.0 : 0.0; });
  }
  if (ss.barometer.enabled) {
    put_sensor("baro_altitude", 1, [&](int i, double* o) { o[0] = world.ReadBarometer(i).altitude_m; });
  }
  if (ss.magnetometer.enabled) {
    put_sensor("mag_field", 3, [&](int i, double* o) { vec3(world.ReadMagnetometer(i).field_B, o); });
  }
}

// The replay channels of `world`: the state, then one per enabled sensor reading.
std::vector<std::pair<std::string, int>> ReplayChannels(const World& world) {
  std::vector<std::pair<std::string, int>> c = {
      {"position", 3}, {"orientation", 4}, {"velocity", 3}, {"motor", 4}, {"alive", 1}};
  const sensors::SensorSettings& ss = world.sensor_settings();
  if (ss.imu.enabled) c.insert(c.end(), {{"imu_gyro", 3}, {"imu_accel", 3}});
  if (ss.gps.enabled) c.insert(c.end(), {{"gps_position", 3}, {"gps_velocity", 3}, {"gps_valid", 1}});
  if (ss.barometer.enabled) c.push_back({"baro_altitude", 1});
  if (ss.magnetometer.enabled) c.push_back({"mag_field", 3});
  return c;
}

void Snapshot(const World& world, const std::vector<int>& camera_drones,
              const WorldSettings& settings, const std::filesystem::path& dir,
              std::vector<std::filesystem::path>* files) {
  std::filesystem::create_directories(dir);
  CameraImage img;
  for (int i : camera_drones) {
    const CameraConfig& cam = settings.vehicles[i].camera;
    world.RenderCamera(i, cam, &img);
    const std::string stem = fmt::format("{}_t{:06.1f}", world.name(i), world.time_s());
    const auto depth = dir / (stem + "_depth.png");
    const auto seg = dir / (stem + "_segmentation.png");
    const auto depth_prev = dir / (stem + "_depth_preview.png");
    const auto seg_prev = dir / (stem + "_segmentation_preview.png");
    WriteDepthPng(depth, img);
    WriteSegmentationPng(seg, img);
    WriteDepthPreviewPng(depth_prev, img, std::min(cam.max_range_m, 50.0));
    WriteSegmentationPreviewPng(seg_prev, img);
    files->insert(files->end(), {depth, seg, depth_prev, seg_prev});
  }
}

}  // namespace

FlyResult RunFly(const FlyConfig& config, const std::filesystem::path& out_dir,
                 const nlohmann::json& resolved_config) {
  config.Validate();
  ThreadPool pool(config.world.threads);
  World world(config.world, &pool);
  world.CheckNoDroneOverlaps();  // bodies overlapping at the start: a settings error
  const int n = world.num_drones();

  std::vector<MissionRunner> runners;
  runners.reserve(n);
  for (int i = 0; i < n; ++i) runners.emplace_back(config.mission, &world, i);

  std::vector<io::ReplayAgent> agents;
  for (int i = 0; i < n; ++i) {
    agents.push_back({i, 0, "quadrotor", world.airframe(i).collision_radius_m});
  }
  io::ReplayWriter replay("fly", world.tick_s() * config.fly.replay_every_ticks,
                          config.world.seed, agents);
  for (const auto& [name, dim] : ReplayChannels(world)) replay.AddChannel(name, dim);
  replay.SetConfig(resolved_config);
  nlohmann::json scene = SceneToJson(world.scene());
  nlohmann::json names = nlohmann::json::array();
  for (int i = 0; i < n; ++i) names.push_back(world.name(i));
  scene["agent_names"] = names;
  replay.SetScene(scene);

  std::vector<int> camera_drones;
  for (int i = 0; i < n; ++i) {
    if (config.world.vehicles[i].camera.enabled) camera_drones.push_back(i);
  }
  const int64_t camera_every =
      config.fly.camera_every_s > 0
          ? std::max<int64_t>(1, std::llround(config.fly.camera_every_s / world.tick_s()))
          : 0;

  FlyResult result;
  result.drones.resize(n);
  std::vector<Eigen::Vector3d> last_p(n);
  for (int i = 0; i < n; ++i) {
    result.drones[i].name = world.name(i);
    last_p[i] = world.state(i).p_WB;
  }
  std::vector<double> scratch;
  std::vector<nlohmann::json> pending_events;
  int64_t last_snapshot_tick = -1;
  RecordFrame(world, &replay, &scratch);

  const int64_t max_ticks = std::llround(config.fly.max_time_s / world.tick_s());
  const auto wall_start = std::chrono::steady_clock::now();
  while (world.tick() < max_ticks) {
    bool all_done = true;
    for (auto& r : runners) {
      r.Update();
      all_done = all_done && r.finished();
    }
    if (all_done) break;
    world.Step(1);
    for (const WorldEvent& e : world.events()) {
      pending_events.push_back(EventJson(e, world));
      if (e.kind == WorldEvent::Kind::kCrash || e.kind == WorldEvent::Kind::kOutOfBounds) {
        ++result.drones[e.drone].crashes;
      }
    }
    for (int i = 0; i < n; ++i) {
      const physics::QuadrotorState& x = world.state(i);
      result.drones[i].distance_m += (x.p_WB - last_p[i]).norm();
      result.drones[i].max_speed_mps = std::max(result.drones[i].max_speed_mps, x.v_WB.norm());
      last_p[i] = x.p_WB;
    }
    if (world.tick() % config.fly.replay_every_ticks == 0) {
      RecordFrame(world, &replay, &scratch);
      for (auto& e : pending_events) replay.AddEvent(std::move(e));
      pending_events.clear();
    }
    if (camera_every > 0 && !camera_drones.empty() && world.tick() % camera_every == 0) {
      Snapshot(world, camera_drones, config.world, out_dir / "camera", &result.camera_files);
      last_snapshot_tick = world.tick();
    }
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (world.tick() % config.fly.replay_every_ticks != 0 || !pending_events.empty()) {
    RecordFrame(world, &replay, &scratch);  // the final state is always in the replay
    for (auto& e : pending_events) replay.AddEvent(std::move(e));
  }
  if (!camera_drones.empty() && last_snapshot_tick != world.tick()) {
    Snapshot(world, camera_drones, config.world, out_dir / "camera", &result.camera_files);
  }

  result.ticks = world.tick();
  result.sim_time_s = world.time_s();
  result.state_hash = world.StateHash();
  result.all_completed = true;
  for (int i = 0; i < n; ++i) {
    DroneSummary& d = result.drones[i];
    const auto& p = world.state(i).p_WB;
    d.final_p_m = {p.x(), p.y(), p.z()};
    d.steps_total = static_cast<int>(config.mission.steps.size());
    d.steps = runners[i].outcomes();
    for (const auto& o : d.steps) d.steps_succeeded += o.succeeded ? 1 : 0;
    d.completed = runners[i].completed();
    result.all_completed = result.all_completed && d.completed;
  }
  // Run-dependent numbers go to "run", outside the deterministic frames, events and outcome.
  replay.SetOutcome(result.OutcomeJson());
  replay.SetRun({{"wall_time_s", result.wall_time_s},
                 {"real_time_factor", result.ToJson()["real_time_factor"]}});
  std::filesystem::create_directories(out_dir / "replays");
  result.replay_path = out_dir / "replays" / "flight.json";
  replay.Save(result.replay_path);
  return result;
}

}  // namespace counterswarm::world
