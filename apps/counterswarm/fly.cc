// `counterswarm fly`: scripted flights of one or more drones in a world (docs/fly.md).
//
//   counterswarm fly [--settings FILE] [--mission FILE] [--drones N] [--seed S] [--camera]
//                    [--set key=value ...] [--threads T] [--out DIR]
//
// Builds the world of the settings (default: blocks map, one generic quad), flies the
// mission (default: configs/missions/square.toml, built in), writes a run directory
// (config.toml, meta.json, replays/flight.json, camera/*.png) and prints a summary table.
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "command.h"
#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/io/run_dir.h"
#include "counterswarm/world/fly_session.h"

namespace counterswarm::app {
namespace {

struct FlyCli {
  ConfigOptions config;        // --config (alias of --settings) and --set
  std::string settings_file;   // --settings
  std::string mission_file;    // --mission
  std::string out = "runs/fly";
  int drones = 0;              // 0: the vehicles of the settings
  int64_t seed = -1;           // -1: the settings' seed
  int threads = 0;             // 0: the settings' threads
  bool camera = false;
};

// config::FromFile, with the file named in range errors that Validate() raises too.
template <class C>
C Load(const std::string& path, const std::vector<std::string>& overrides) {
  try {
    return config::FromFile<C>(path, overrides);
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0 || what.rfind("--set", 0) == 0) throw;
    throw Error(path + ": " + what);
  }
}

void RunFlyCommand(const FlyCli& cli) {
  ThrowUnless(cli.settings_file.empty() || cli.config.config_file.empty(),
              "give the settings either as --settings or as --config, not both");
  const std::string settings =
      cli.settings_file.empty() ? cli.config.config_file : cli.settings_file;
  world::FlyConfig cfg = settings.empty()
                             ? config::FromOverrides<world::FlyConfig>(cli.config.overrides)
                             : Load<world::FlyConfig>(settings, cli.config.overrides);
  if (!cli.mission_file.empty()) cfg.mission = Load<world::Mission>(cli.mission_file, {});
  if (cli.seed >= 0) {
    cfg.world.seed = static_cast<uint64_t>(cli.seed);
    cfg.world.map.seed = static_cast<uint64_t>(cli.seed);
  }
  if (cli.threads > 0) cfg.world.threads = cli.threads;
  if (cli.drones > 0) world::MakeDroneRow(&cfg.world, cli.drones, cfg.fly.spacing_m);
  if (cli.camera) {
    for (auto& v : cfg.world.vehicles) v.camera.enabled = true;
  }
  cfg.Validate();

  const std::string resolved = config::ToTomlString(cfg);
  io::RunDir run(cli.out, resolved, CommandLine());
  // The replay header carries the resolved config as JSON (toml++ formats tables as JSON).
  std::ostringstream js;
  js << toml::json_formatter{config::ToTable(cfg)};
  const nlohmann::json config_json = nlohmann::json::parse(js.str());

  std::printf("counterswarm fly: %zu drone(s), map '%s' (%zu boxes), mission '%s' (%zu steps)\n",
              cfg.world.vehicles.size(), cfg.world.map.name.c_str(),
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
  const double rtf = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
  std::printf("\nsim time %.2f s (%lld ticks), wall time %.3f s, real-time factor %.0fx\n",
              r.sim_time_s, static_cast<long long>(r.ticks), r.wall_time_s, rtf);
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
  AddConfigOptions(cmd, &cli->config);
  cmd.add_option("--settings", cli->settings_file,
                 "world settings TOML (map, physics, control, vehicles, [fly], [mission]); "
                 "defaults when omitted (configs/fly-default.toml shows them)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--mission", cli->mission_file,
                 "mission script TOML (replaces [mission]; default: the built-in square)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--out", cli->out, "run directory")->capture_default_str();
  cmd.add_option("--drones", cli->drones,
                 "fly N copies of the first vehicle in a row along y (fly.spacing_m apart)")
      ->check(CLI::Range(1, 10000));
  cmd.add_option("--seed", cli->seed, "seed of the world and of the map (seed, map.seed)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--threads", cli->threads, "threads stepping drones (results do not depend on it)")
      ->check(CLI::Range(1, 256));
  cmd.add_flag("--camera", cli->camera,
               "enable every vehicle's camera: depth/segmentation PNGs into DIR/camera/");
  cmd.callback([cli] { RunFlyCommand(*cli); });
}

RegisterCommand fly_command("", "fly", "Scripted flights of one or more drones in a world",
                            SetupFly);

}  // namespace
}  // namespace counterswarm::app
