// `counterswarm fly`: scripted flights of one or more drones in a world (docs/fly.md).
//
//   counterswarm fly [--settings FILE] [--mission FILE] [--airframe NAME] [--drones N]
//                    [--seed S] [--camera] [--set key=value ...] [--threads T] [--out DIR]
//                    [--force]
//
// Builds the world of the settings (default: blocks map, one generic quad), flies the
// mission (default: configs/missions/square.toml, built in), writes a run directory
// (config.toml, meta.json, replays/flight.json, camera/*.png) and prints a summary table.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <set>
#include <memory>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "command.h"
#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/io/run_dir.h"
#include "counterswarm/physics/airframe.h"
#include "counterswarm/world/fly_session.h"
#include "counterswarm/world/world.h"
#include "out_dir.h"

namespace counterswarm::app {
namespace {

struct FlyCli {
  ConfigOptions config;        // --config (alias of --settings) and --set
  std::string settings_file;   // --settings
  std::string mission_file;    // --mission
  std::string airframe;        // --airframe: every vehicle's airframe
  std::string out = "runs/fly";
  int drones = 0;              // 0: the vehicles of the settings
  int64_t seed = -1;           // -1: the settings' seed
  int threads = 0;             // 0: the settings' threads
  bool camera = false;
  bool force = false;
};

// load(), with the file named in errors that name neither it nor --set (FILE:LINE where
// the error names a key of the file: world/config_file.h).
template <class F>
auto Load(const std::string& path, F load) {
  try {
    return load();
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0 || what.rfind("--set", 0) == 0) throw;
    throw Error(path + ": " + what);
  }
}

// Where vehicle i's airframe name came from, for an unknown-airframe error:
// "FILE:LINE: vehicles[i].airframe" or "--airframe" (--set cannot reach into [[vehicles]]).
std::string AirframeSource(const FlyCli& cli, const std::string& settings, size_t i) {
  if (!cli.airframe.empty()) return "--airframe";
  const std::string key = fmt::format("vehicles[{}].airframe", i);
  if (settings.empty()) return key;
  const toml::table t = config::ParseTomlFile(settings);
  return config::Where(settings, t["vehicles"][i]["airframe"].node()) + key;
}

// Loads each vehicle's airframe once, so an unknown name is an error naming where it was
// given and listing the available airframes (physics::LoadAirframeByName).
void CheckAirframes(const world::FlyConfig& cfg, const FlyCli& cli, const std::string& settings) {
  std::set<std::string> seen;
  for (size_t i = 0; i < cfg.world.vehicles.size(); ++i) {
    const std::string& name = cfg.world.vehicles[i].airframe;
    if (!seen.insert(name).second) continue;
    try {
      physics::LoadAirframeByName(name);
    } catch (const Error& e) {
      // --drones copies vehicle 0, so the name came from there.
      throw Error(fmt::format("{}: {}", AirframeSource(cli, settings, cli.drones > 0 ? 0 : i),
                              e.what()));
    }
  }
}

// The straight-line path a drone's mission plans (start, takeoff, goto, path waypoints,
// altitude, velocity legs, land), as the points where each leg ends. Steps that do not move
// it (hover, yaw) or whose motion is not planned (yaw_rate turns while holding position;
// attitude, rates, motors and free depend on the dynamics) are skipped; velocity_body legs
// are taken in the start heading and velocity_yaw_rate legs as straight.
std::vector<std::array<double, 3>> PlannedPath(const world::Mission& mission,
                                               const world::VehicleSettings& v, double ground_z) {
  std::array<double, 3> p = v.start_m;
  p[2] = std::max(p[2], ground_z);
  std::vector<std::array<double, 3>> path = {p};
  auto in_frame = [&](double x, double y, double z) {
    const std::array<double, 3> t = {x, y, z};
    std::array<double, 3> q;
    for (int a = 0; a < 3; ++a) q[a] = t[a] + (mission.frame == "start" ? v.start_m[a] : 0.0);
    return q;
  };
  const double yaw0 = v.start_yaw_deg * std::numbers::pi / 180.0;
  for (const auto& step : mission.steps) {
    if (step.action == "takeoff") {
      p[2] = v.start_m[2] + step.altitude_m;
    } else if (step.action == "goto") {
      p = in_frame(step.target_m[0], step.target_m[1], step.target_m[2]);
    } else if (step.action == "path") {
      for (size_t k = 0; k + 2 < step.waypoints_m.size(); k += 3) {
        path.push_back(
            in_frame(step.waypoints_m[k], step.waypoints_m[k + 1], step.waypoints_m[k + 2]));
      }
      p = path.back();
      continue;
    } else if (step.action == "altitude") {
      p[2] = in_frame(0, 0, step.z_m)[2];
    } else if (step.action == "velocity" || step.action == "velocity_yaw_rate") {
      for (int a = 0; a < 3; ++a) p[a] += step.velocity_mps[a] * step.duration_s;
    } else if (step.action == "velocity_body") {
      const auto& b = step.velocity_mps;
      p[0] += (std::cos(yaw0) * b[0] - std::sin(yaw0) * b[1]) * step.duration_s;
      p[1] += (std::sin(yaw0) * b[0] + std::cos(yaw0) * b[1]) * step.duration_s;
      p[2] += b[2] * step.duration_s;
    } else if (step.action == "land") {
      p[2] = ground_z;
    } else {
      continue;
    }
    path.push_back(p);
  }
  return path;
}

// A --drones row on the blocks map must fly where no box can be: every point of each
// drone's planned path inside map.clear_radius_m of the origin or above the tallest box
// (checked every 0.25 m along the legs). Otherwise a drone may fly into a box.
// `single` is the settings before the row was made (its first vehicle is the row's model).
void CheckRowFitsClearArea(const world::FlyConfig& cfg, const world::WorldSettings& single,
                           int drones) {
  const auto& map = cfg.world.map;
  if (drones <= 0 || map.name != "blocks") return;
  const double top = map.ground_z_m + map.block_height_m[1] + 1.0;  // 1 m margin
  auto fits = [&](const world::WorldSettings& w, std::string* what) {
    for (const auto& v : w.vehicles) {
      const auto path = PlannedPath(cfg.mission, v, map.ground_z_m);
      for (size_t k = 0; k < path.size(); ++k) {
        const auto& q = path[k];
        const auto& from = path[k == 0 ? 0 : k - 1];
        const double len = std::hypot(q[0] - from[0], q[1] - from[1], q[2] - from[2]);
        const int samples = 1 + static_cast<int>(len / 0.25);
        for (int i = 0; i <= samples; ++i) {
          const double t = static_cast<double>(i) / samples;
          std::array<double, 3> p;
          for (int a = 0; a < 3; ++a) p[a] = from[a] + t * (q[a] - from[a]);
          if (std::hypot(p[0], p[1]) > map.clear_radius_m && p[2] < top) {
            *what = fmt::format("{} {} ({:.1f}, {:.1f}, {:.1f}) m", v.name,
                                k == 0 ? "starts at" : "would fly through", p[0], p[1], p[2]);
            return false;
          }
        }
      }
    }
    return true;
  };
  std::string what;
  if (fits(cfg.world, &what)) return;
  int most = 0;  // the longest row that fits
  for (int n = drones - 1; n >= 1 && most == 0; --n) {
    world::WorldSettings w = single;
    world::MakeDroneRow(&w, n, cfg.fly.spacing_m);
    std::string ignored;
    if (fits(w, &ignored)) most = n;
  }
  throw Error(fmt::format(
      "--drones {}: the row does not fit the blocks map's clear area ({} m around the origin, "
      "map.clear_radius_m; boxes up to {} m tall stand outside it): {}; {} with "
      "fly.spacing_m = {} and mission '{}'; use fewer drones, a smaller fly.spacing_m, a "
      "larger map.clear_radius_m or --set map.name=empty",
      drones, map.clear_radius_m, map.block_height_m[1], what,
      most > 0 ? fmt::format("at most {} drones fit", most) : std::string("no row fits"),
      cfg.fly.spacing_m, cfg.mission.name));
}

void RunFlyCommand(const FlyCli& cli) {
  ThrowUnless(cli.settings_file.empty() || cli.config.config_file.empty(),
              "give the settings either as --settings or as --config, not both");
  const std::string settings =
      cli.settings_file.empty() ? cli.config.config_file : cli.settings_file;
  world::FlyConfig cfg =
      settings.empty()
          ? world::FlyConfigFromOverrides(cli.config.overrides)
          : Load(settings, [&] { return world::LoadFlyConfig(settings, cli.config.overrides); });
  if (!cli.mission_file.empty()) {
    cfg.mission = Load(cli.mission_file, [&] { return world::LoadMission(cli.mission_file); });
  }
  if (cli.seed >= 0) {
    cfg.world.seed = static_cast<uint64_t>(cli.seed);
    cfg.world.map.seed = static_cast<uint64_t>(cli.seed);
  }
  if (cli.threads > 0) cfg.world.threads = cli.threads;
  if (!cli.airframe.empty()) {
    for (auto& v : cfg.world.vehicles) v.airframe = cli.airframe;
  }
  const world::WorldSettings single = cfg.world;
  if (cli.drones > 0) world::MakeDroneRow(&cfg.world, cli.drones, cfg.fly.spacing_m);
  if (cli.camera) {
    for (auto& v : cfg.world.vehicles) v.camera.enabled = true;
  }
  // Everything is checked before anything is printed or written: the config, the
  // airframes, the row, the world itself (a start inside a box or out of bounds, bodies
  // overlapping at the start) and each drone's mission in it (goto targets in the bounds).
  cfg.Validate();
  CheckAirframes(cfg, cli, settings);
  CheckRowFitsClearArea(cfg, single, cli.drones);
  {  // RunFly builds them again; building is cheap
    world::World probe(cfg.world);
    probe.CheckNoDroneOverlaps();
    for (int i = 0; i < probe.num_drones(); ++i) {
      const world::MissionRunner runner(cfg.mission, &probe, i);
    }
  }
  PrepareOutDir(cli.out, cli.force);
  for (const std::string& w : world::FlyWarnings(cfg)) {
    std::fprintf(stderr, "counterswarm: warning: %s\n", w.c_str());
  }

  const std::string resolved = config::ToTomlString(cfg);
  io::RunDir run(cli.out, resolved, CommandLine());
  // The replay header carries the resolved config as JSON (toml++ formats tables as JSON).
  std::ostringstream js;
  js << toml::json_formatter{config::ToTable(cfg)};
  const nlohmann::json config_json = nlohmann::json::parse(js.str());

  std::vector<std::string> airframes;  // distinct, in vehicle order
  for (const auto& v : cfg.world.vehicles) {
    if (std::find(airframes.begin(), airframes.end(), v.airframe) == airframes.end()) {
      airframes.push_back(v.airframe);
    }
  }
  std::printf("counterswarm fly: %zu drone(s) (%s), map '%s' (%zu boxes), mission '%s' (%zu "
              "steps)\n",
              cfg.world.vehicles.size(), fmt::format("{}", fmt::join(airframes, ", ")).c_str(),
              cfg.world.map.name.c_str(),
              cfg.world.map.name == "blocks" ? static_cast<size_t>(cfg.world.map.num_blocks) : 0,
              cfg.mission.name.c_str(), cfg.mission.steps.size());
  const world::FlyResult r = world::RunFly(cfg, run.root(), config_json);

  std::printf("\n%-10s %10s %10s %8s %26s %7s %9s\n", "drone", "dist [m]", "vmax [m/s]",
              "crashes", "final position [m]", "steps", "completed");
  for (const auto& d : r.drones) {
    const std::string pos =
        fmt::format("({:.2f}, {:.2f}, {:.2f})", d.final_p_m[0], d.final_p_m[1], d.final_p_m[2]);
    const std::string steps = fmt::format("{}/{}", d.steps_succeeded, d.steps_total);
    std::printf("%-10s %10.2f %10.2f %8d %26s %7s %9s\n", d.name.c_str(), d.distance_m,
                d.max_speed_mps, d.crashes, pos.c_str(), steps.c_str(), d.completed ? "yes" : "no");
  }
  for (const auto& d : r.drones) {  // why each failed step failed
    for (size_t k = 0; k < d.steps.size(); ++k) {
      const world::StepOutcome& o = d.steps[k];
      if (o.succeeded || o.result == "not_run") continue;
      std::printf("%s: step %zu (%s) %s at t = %.2f s\n", d.name.c_str(), k, o.action.c_str(),
                  o.result.c_str(), o.end_s);
    }
  }
  const double rtf = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
  std::printf("\nsim time %.2f s (%lld ticks), wall time %.3f s, real-time factor %.0fx\n",
              r.sim_time_s, static_cast<long long>(r.ticks), r.wall_time_s, rtf);
  std::printf("final world state hash %s (the same for the same config and seed)\n",
              world::HashHex(r.state_hash).c_str());
  // The run directory is complete (meta.json end time and summary) before the verdict.
  run.Finish(r.ToJson());
  std::printf("mission completed: %s\n", r.all_completed ? "all drones" : "NOT by every drone");
  std::printf("replay: %s\n", r.replay_path.string().c_str());
  if (!r.camera_files.empty()) {
    std::printf("camera: %zu PNG files in %s\n", r.camera_files.size(),
                (run.root() / "camera").string().c_str());
  }
}

void SetupFly(CLI::App& cmd) {
  auto cli = std::make_shared<FlyCli>();
  const world::WorldSettings d;  // the defaults the flags fall back to (through the settings)
  AddConfigOptions(cmd, &cli->config, "physics.substep_s=0.001 --set map.num_blocks=40");
  cmd.add_option("--settings", cli->settings_file,
                 "world settings TOML (map, physics, control, vehicles, [fly], [mission]); "
                 "configs/fly-default.toml shows every default")
      ->check(CLI::ExistingFile)
      ->default_str("none: the built-in defaults");
  cmd.add_option("--mission", cli->mission_file,
                 "mission script TOML (replaces [mission])")
      ->check(CLI::ExistingFile)
      ->default_str("the built-in square, configs/missions/square.toml");
  cmd.add_option("--airframe", cli->airframe,
                 "airframe of every vehicle: a file of data/airframes without .toml "
                 "(generic_quad, crazyflie2, racer)")
      ->default_str(fmt::format("the settings' vehicles[].airframe ({})", d.vehicles[0].airframe));
  cmd.add_option("--out", cli->out, "run directory (refused if it holds files, see --force)");
  AddForceFlag(cmd, &cli->force);
  cmd.add_option("--drones", cli->drones,
                 "fly N copies of the first vehicle in a row along y (fly.spacing_m apart)")
      ->check(IntegerIn(1, 10000))
      ->default_str(fmt::format("the settings' vehicles ({})", d.vehicles.size()));
  // The seed rule of every verb (perimeter train, train): a whole number in [0, INT64_MAX].
  cmd.add_option("--seed", cli->seed, "seed of the world and of the map (seed, map.seed)")
      ->check(IntegerIn(0, INT64_MAX))
      ->default_str(fmt::format("the settings' seed ({})", d.seed));
  cmd.add_option("--threads", cli->threads, "threads stepping drones (results do not depend on it)")
      ->check(IntegerIn(1, 256))
      ->default_str(fmt::format("the settings' threads ({})", d.threads));
  cmd.add_flag("--camera", cli->camera,
               "enable every vehicle's camera: depth/segmentation PNGs into DIR/camera/");
  cmd.callback([cli] { RunFlyCommand(*cli); });
}

RegisterCommand fly_command("", "fly", "Scripted flights of one or more drones in a world",
                            SetupFly);

}  // namespace
}  // namespace counterswarm::app
