#include "counterswarm/world/fly_session.h"

#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "counterswarm/io/replay.h"
#include "support/error_of.h"
#include "support/temp_dir.h"

namespace counterswarm::world {
namespace {

TEST(FlySession, DefaultMissionCompletesWithoutCrashesAndWritesALoadableReplay) {
  counterswarm::testing::TempDir dir;
  FlyConfig cfg;
  MakeDroneRow(&cfg.world, 2, cfg.fly.spacing_m);
  const FlyResult r = RunFly(cfg, dir.path(), {{"note", "test"}});
  ASSERT_EQ(r.drones.size(), 2u);
  EXPECT_TRUE(r.all_completed);
  for (const auto& d : r.drones) {
    EXPECT_EQ(d.crashes, 0) << d.name;
    EXPECT_TRUE(d.completed) << d.name;
    EXPECT_GT(d.distance_m, 40.0) << d.name;  // the square is 4 x 10 m plus climbs
    EXPECT_GT(d.max_speed_mps, 1.0);
    EXPECT_LT(d.max_speed_mps, 6.5);
    EXPECT_LT(d.final_p_m[2], 0.3) << "landed";
  }
  const io::Replay replay = io::LoadReplay(r.replay_path);
  EXPECT_EQ(replay.env, "fly");
  EXPECT_EQ(replay.agents.size(), 2u);
  EXPECT_EQ(replay.channels.at("position"), 3);
  EXPECT_EQ(replay.channels.at("orientation"), 4);
  EXPECT_EQ(replay.channels.at("velocity"), 3);
  EXPECT_EQ(replay.channels.at("motor"), 4);
  EXPECT_GT(replay.num_frames(), 100);
  EXPECT_EQ(replay.scene["boxes"].size(), static_cast<size_t>(cfg.world.map.num_blocks));
  EXPECT_EQ(replay.config["note"], "test");
  EXPECT_NEAR(replay.t.back(), r.sim_time_s, 1e-9);
  int landed = 0, crashes = 0;
  for (const auto& frame : replay.events) {
    for (const auto& e : frame) {
      landed += e["type"] == "landed";
      crashes += e["type"] == "crash";
    }
  }
  EXPECT_EQ(landed, 2);
  EXPECT_EQ(crashes, 0);
  EXPECT_TRUE(replay.outcome["all_completed"].get<bool>());
  // Last frame: drone 0 on the ground near its start (0, -1.5).
  const auto& last = replay.frames.at("position").back();
  EXPECT_NEAR(last[1], -1.5, 0.6);
}

TEST(FlySession, ResolvedConfigReproducesTheFlight) {
  counterswarm::testing::TempDir dir;
  FlyConfig cfg;
  cfg.world.seed = 5;
  cfg.world.map.seed = 5;
  MakeDroneRow(&cfg.world, 3, cfg.fly.spacing_m);
  cfg.world.threads = 2;
  const FlyResult a = RunFly(cfg, dir.path() / "a");
  // What config.toml of the run holds, loaded again (and on one thread).
  FlyConfig again = config::FromString<FlyConfig>(config::ToTomlString(cfg));
  again.world.threads = 1;
  const FlyResult b = RunFly(again, dir.path() / "b");
  const io::Replay ra = io::LoadReplay(a.replay_path);
  const io::Replay rb = io::LoadReplay(b.replay_path);
  EXPECT_EQ(ra.frames, rb.frames);
  EXPECT_EQ(ra.t, rb.t);
  EXPECT_EQ(ra.scene, rb.scene);
  ASSERT_EQ(a.drones.size(), 3u);
  EXPECT_EQ(a.drones[2].distance_m, b.drones[2].distance_m);
}

// Two runs of the same config and seed (1 and 2 threads) write byte-identical frames,
// events and outcome; the wall time lives in "run" only; both print the same state hash,
// and another seed gives another one.
TEST(FlySession, SameSeedGivesByteIdenticalReplaysAndTheSameStateHash) {
  counterswarm::testing::TempDir dir;
  FlyConfig cfg;
  MakeDroneRow(&cfg.world, 2, cfg.fly.spacing_m);
  cfg.world.threads = 1;
  const FlyResult a = RunFly(cfg, dir.path() / "a");
  cfg.world.threads = 2;
  const FlyResult b = RunFly(cfg, dir.path() / "b");
  auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
  };
  const nlohmann::json ja = read(a.replay_path), jb = read(b.replay_path);
  for (const char* key : {"frames", "events", "outcome", "scene", "agents", "seed", "dt"}) {
    EXPECT_EQ(ja[key].dump(), jb[key].dump()) << key;
  }
  EXPECT_FALSE(ja["outcome"].contains("wall_time_s"));
  EXPECT_FALSE(ja["outcome"].contains("real_time_factor"));
  EXPECT_TRUE(ja["run"].contains("wall_time_s"));
  EXPECT_TRUE(ja["run"].contains("real_time_factor"));
  EXPECT_EQ(ja["version"], "1.1");
  EXPECT_NE(a.state_hash, 0u);
  EXPECT_EQ(a.state_hash, b.state_hash);
  EXPECT_EQ(ja["outcome"]["state_hash"], HashHex(a.state_hash));
  EXPECT_EQ(HashHex(0x1234), "0x0000000000001234");
  cfg.world.seed = 2;  // the same map (map.seed), another world seed; the square mission
  cfg.fly.max_time_s = 5;  // draws nothing, so fly a shorter session to change the state
  const FlyResult c = RunFly(cfg, dir.path() / "c");
  EXPECT_NE(c.state_hash, a.state_hash);
}

// Custom boxes ([[map.boxes]]) are part of the scene: the camera sees them, a drone flying
// into one crashes on it, and the replay lists them first.
TEST(FlySession, CustomBoxesAreSeenHitAndRecorded) {
  counterswarm::testing::TempDir dir;
  FlyConfig cfg = config::FromString<FlyConfig>(R"(
[map]
name = "empty"
[[map.boxes]]
min_m = [10.0, -3.0, 0.0]
max_m = [12.0, 3.0, 8.0]
[[vehicles]]
name = "d"
start_m = [0.0, 0.0, 3.0]
[mission]
frame = "world"
[[mission.steps]]
action = "velocity"
velocity_mps = [6.0, 0.0, 0.0]
duration_s = 5.0
)");
  {
    World w(cfg.world);
    ASSERT_EQ(w.scene().boxes.size(), 1u);
    CameraConfig cam;
    cam.width = 33;
    cam.height = 25;
    CameraImage img;
    w.RenderCamera(0, cam, &img);
    // The centre ray hits the box face at x = 10 from the camera at x = 0.10.
    EXPECT_NEAR(img.depth(16, 12), 9.9, 0.02);
    EXPECT_EQ(img.seg(16, 12), kSegBoxBase + 0);
  }
  const FlyResult r = RunFly(cfg, dir.path());
  EXPECT_EQ(r.drones[0].crashes, 1);
  EXPECT_EQ(r.drones[0].steps[0].result, "crashed");
  const io::Replay replay = io::LoadReplay(r.replay_path);
  ASSERT_EQ(replay.scene["boxes"].size(), 1u);
  EXPECT_EQ(replay.scene["boxes"][0][0][0], 10.0);
  int box_crashes = 0;
  for (const auto& frame : replay.events) {
    for (const auto& e : frame) box_crashes += e["type"] == "crash" && e.value("box", -1) == 0;
  }
  EXPECT_EQ(box_crashes, 1);
  // A vehicle starting inside a custom box is refused.
  cfg.world.vehicles[0].start_m = {11.0, 0.0, 3.0};
  const std::string inside = testing::ErrorOf([&] { RunFly(cfg, dir.path() / "in"); });
  EXPECT_NE(inside.find("vehicle 'd' starts at (11, 0, 3), within its collision radius"),
            std::string::npos) << inside;
}

// configs/missions/modes.toml flies every command mode and every step succeeds.
TEST(FlySession, CommittedModesMissionFliesEveryModeAndCompletes) {
  counterswarm::testing::TempDir dir;
  FlyConfig cfg;
  cfg.world.map.name = "empty";
  cfg.mission = LoadMission(std::filesystem::path(CS_SOURCE_DIR) / "configs/missions/modes.toml");
  std::set<std::string> actions;
  for (const auto& s : cfg.mission.steps) actions.insert(s.action);
  EXPECT_EQ(actions.size(), MissionActions().size()) << "every action appears";
  const FlyResult r = RunFly(cfg, dir.path());
  for (const auto& o : r.drones[0].steps) {
    EXPECT_TRUE(o.succeeded) << o.action << " at " << o.start_s << " s: " << o.result;
  }
  EXPECT_TRUE(r.all_completed);
  EXPECT_EQ(r.drones[0].crashes, 0);
}

// Enabled sensors are recorded: one channel per reading; noise off gives the truth.
TEST(FlySession, EnabledSensorsAreRecordedInTheReplay) {
  counterswarm::testing::TempDir dir;
  FlyConfig cfg = config::FromString<FlyConfig>(R"(
[fly]
max_time_s = 2.0
[sensors]
noise = false
[sensors.imu]
enabled = true
[sensors.gps]
enabled = true
[sensors.barometer]
enabled = true
[sensors.magnetometer]
enabled = true
)");
  const FlyResult r = RunFly(cfg, dir.path());
  const io::Replay replay = io::LoadReplay(r.replay_path);
  for (const char* c : {"imu_gyro", "imu_accel", "gps_position", "gps_velocity", "gps_valid",
                        "baro_altitude", "mag_field"}) {
    EXPECT_TRUE(replay.channels.count(c)) << c;
  }
  // Ideal sensors: the GPS position is the recorded position (both rounded to float32).
  EXPECT_EQ(replay.frames.at("gps_position").back(), replay.frames.at("position").back());
  EXPECT_EQ(replay.frames.at("gps_valid").back()[0], 1.0);
  // Without sensors the replay has only the state channels.
  FlyConfig plain;
  plain.fly.max_time_s = 1.0;
  EXPECT_EQ(io::LoadReplay(RunFly(plain, dir.path() / "plain").replay_path).channels.size(), 5u);
}

TEST(FlySession, CameraSnapshotsAreWritten) {
  counterswarm::testing::TempDir dir;
  FlyConfig cfg = config::FromString<FlyConfig>(R"(
[fly]
max_time_s = 3.0
camera_every_s = 1.0
[[vehicles]]
[vehicles.camera]
enabled = true
width = 16
height = 12
[mission]
[[mission.steps]]
action = "takeoff"
[[mission.steps]]
action = "hover"
duration_s = 10.0
)");
  const FlyResult r = RunFly(cfg, dir.path());
  EXPECT_FALSE(r.all_completed) << "3 s are too short for the mission";
  EXPECT_NEAR(r.sim_time_s, 3.0, 1e-9);
  // Periodic snapshots at 1, 2 and 3 s (the last one is also the end), 4 files each.
  EXPECT_EQ(r.camera_files.size(), 12u);
  for (const auto& f : r.camera_files) EXPECT_TRUE(std::filesystem::exists(f)) << f;
}

TEST(FlySession, ConfigErrorsNameTheKey) {
  const std::string msg =
      testing::ErrorOf([] { config::FromString<FlyConfig>("[fly]\nmax_time = 3.0\n", "s.toml"); });
  EXPECT_NE(msg.find("s.toml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("fly.max_time"), std::string::npos) << msg;
  EXPECT_THROW(config::FromString<FlyConfig>("[mission]\nframe = \"sky\"\n"), Error);
}

// A [mission] table without steps is an error naming the file and line, not the built-in
// square; range errors name FILE:LINE or --set (issue 10 section 4).
TEST(FlySession, LoadFlyConfigRefusesAMissionWithoutSteps) {
  counterswarm::testing::TempDir dir;
  const auto path = dir.Write("s.toml", "seed = 3\n[mission]\nname = \"nothing\"\n");
  const std::string e = testing::ErrorOf([&] { LoadFlyConfig(path); });
  EXPECT_EQ(e.rfind(path.string() + ":2: [mission] has no steps", 0), 0u) << e;
  // No [mission] at all: the built-in square.
  const FlyConfig c = LoadFlyConfig(dir.Write("t.toml", "seed = 3\n"));
  EXPECT_EQ(c.mission.steps.size(), Mission{}.steps.size());
  const auto fast = dir.Write("u.toml", "[fly]\nmax_time_s = 1e9\n");
  const std::string f = testing::ErrorOf([&] { LoadFlyConfig(fast); });
  EXPECT_EQ(f.rfind(fast.string() + ":2: fly.max_time_s", 0), 0u) << f;
  const std::string set = testing::ErrorOf([] { FlyConfigFromOverrides({"fly.max_time_s=-1"}); });
  EXPECT_EQ(set.rfind("--set: fly.max_time_s", 0), 0u) << set;
}

// A camera above kCameraWarnPixels per snapshot is warned about (a 4096 x 4096 one takes
// about 11 s per snapshot); the default camera is not.
TEST(FlySession, BigCamerasAreWarnedAbout) {
  FlyConfig cfg;
  EXPECT_TRUE(FlyWarnings(cfg).empty());
  cfg.world.vehicles[0].camera.enabled = true;
  EXPECT_TRUE(FlyWarnings(cfg).empty()) << "128 x 96 px";
  cfg.world.vehicles[0].camera.width = 4096;
  cfg.world.vehicles[0].camera.height = 4096;
  cfg.fly.camera_every_s = 5.0;
  cfg.fly.max_time_s = 180.0;
  const std::vector<std::string> w = FlyWarnings(cfg);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("vehicles[0] 'drone0': 4096 x 4096 px"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("about 10.9 s per snapshot round, up to 37 rounds"), std::string::npos) << w[0];
  cfg.world.vehicles[0].camera.enabled = false;
  EXPECT_TRUE(FlyWarnings(cfg).empty()) << "a disabled camera takes no snapshots";
}

TEST(FlySession, CommittedFlyDefaultMatchesTheBuiltInDefaults) {
  const FlyConfig file =
      config::FromFile<FlyConfig>(std::string(CS_SOURCE_DIR) + "/configs/fly-default.toml");
  FlyConfig defaults;  // named: a FlyConfig{} temporary trips g++ 12's -Wmaybe-uninitialized
  EXPECT_EQ(config::ToTomlString(file), config::ToTomlString(defaults));
}

}  // namespace
}  // namespace counterswarm::world
