#include "counterswarm/world/settings.h"

#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "counterswarm/world/fly_session.h"
#include "counterswarm/world/world.h"
#include "support/error_of.h"
#include "support/temp_dir.h"

namespace counterswarm::world {
namespace {

using testing::ErrorOf;

std::filesystem::path Write(const testing::TempDir& dir, const std::string& text) {
  return dir.Write("settings.toml", text);
}

std::string LoadError(const std::filesystem::path& path) {
  return ErrorOf([&] { LoadWorldSettings(path); });
}

TEST(Settings, EmptyFileGivesTheDefaults) {
  counterswarm::testing::TempDir dir;
  const WorldSettings s = LoadWorldSettings(Write(dir, ""));
  EXPECT_EQ(s.map.name, "blocks");
  ASSERT_EQ(s.vehicles.size(), 1u);
  EXPECT_EQ(s.vehicles[0].airframe, "generic_quad");
  EXPECT_DOUBLE_EQ(s.physics.substep_s, 0.002);
  EXPECT_EQ(s.physics.substeps_per_tick, 10);
}

TEST(Settings, ParsesVehiclesMapPhysicsAndCamera) {
  counterswarm::testing::TempDir dir;
  const auto path = Write(dir, R"(
seed = 5
[map]
name = "empty"
[physics]
wind_mps = [1.0, 0.0, 0.0]
[control]
takeoff_height_m = 4.0
[[vehicles]]
name = "alpha"
start_m = [1.0, 2.0, 0.0]
[vehicles.camera]
width = 32
pitch_deg = 20.0
[[vehicles]]
name = "bravo"
airframe = "racer"
start_m = [5.0, 0.0, 3.0]
start_yaw_deg = 90.0
)");
  const WorldSettings s = LoadWorldSettings(path, {"map.ground_z_m=0.5"});
  EXPECT_EQ(s.seed, 5u);
  EXPECT_EQ(s.map.name, "empty");
  EXPECT_DOUBLE_EQ(s.map.ground_z_m, 0.5);
  EXPECT_DOUBLE_EQ(s.physics.wind_W.x(), 1.0);
  EXPECT_DOUBLE_EQ(s.control.takeoff_height_m, 4.0);
  ASSERT_EQ(s.vehicles.size(), 2u);
  EXPECT_EQ(s.vehicles[0].camera.width, 32);
  EXPECT_DOUBLE_EQ(s.vehicles[0].camera.pitch_deg, 20.0);
  EXPECT_EQ(s.vehicles[1].airframe, "racer");
  World w(s);
  ASSERT_EQ(w.num_drones(), 2);
  EXPECT_EQ(w.name(1), "bravo");
  EXPECT_TRUE(w.state(0).landed);
  EXPECT_FALSE(w.state(1).landed);  // start z above the ground: hovering
  EXPECT_NEAR(w.Sense(1).euler_rpy.z(), std::numbers::pi / 2, 1e-9);
  EXPECT_NE(w.airframe(1).mass_kg, w.airframe(0).mass_kg);
}

// The resolved settings a run directory records (config.toml) must read back as the same
// settings. Every top-level key and keys of every section and of a second vehicle are set
// away from their defaults and checked one by one: a key the writer (or Visit) drops
// comes back as its default and fails here. (Comparing ToToml(FromToml(ToToml(s))) with
// ToToml(s) alone cannot see a dropped key: it is missing from both sides.)
TEST(Settings, ResolvedSettingsRoundTripKeepsEveryField) {
  WorldSettings s;
  s.seed = 42;
  s.threads = 3;
  s.drone_collisions = false;
  s.map.name = "empty";
  s.map.seed = 9;
  s.map.num_blocks = 3;
  s.map.ground_z_m = 0.25;
  s.map.bounds_max_m = {90.0, 91.0, 70.0};
  s.map.friction = 0.4;
  s.physics.substep_s = 0.001;
  s.physics.substeps_per_tick = 20;
  s.physics.drag = false;
  s.physics.wind_W = Eigen::Vector3d(1.5, -0.5, 0.25);
  s.physics.integrator = physics::Integrator::kRk4;
  s.physics.crash_speed_mps = 2.5;
  s.control.takeoff_height_m = 4.5;
  s.control.land_speed_mps = 0.3;
  s.vehicles.push_back(VehicleSettings{});
  VehicleSettings& v = s.vehicles[1];
  v.name = "second";
  v.airframe = "racer";
  v.start_m = {1.0, 2.0, 3.0};
  v.start_yaw_deg = 33.0;
  v.camera.enabled = true;
  v.camera.width = 64;
  v.camera.pitch_deg = 12.5;
  v.camera.offset_m = {0.2, 0.1, -0.05};

  const std::string toml = config::ToTomlString(s);
  const WorldSettings b = config::FromString<WorldSettings>(toml);
  EXPECT_EQ(b.seed, 42u) << toml;
  EXPECT_EQ(b.threads, 3);
  EXPECT_FALSE(b.drone_collisions);
  EXPECT_EQ(b.map.name, "empty");
  EXPECT_EQ(b.map.seed, 9u);
  EXPECT_EQ(b.map.num_blocks, 3);
  EXPECT_DOUBLE_EQ(b.map.ground_z_m, 0.25);
  EXPECT_EQ(b.map.bounds_max_m, (std::array<double, 3>{90.0, 91.0, 70.0}));
  EXPECT_DOUBLE_EQ(b.map.friction, 0.4);
  EXPECT_DOUBLE_EQ(b.physics.substep_s, 0.001);
  EXPECT_EQ(b.physics.substeps_per_tick, 20);
  EXPECT_FALSE(b.physics.drag);
  EXPECT_EQ(b.physics.wind_W, Eigen::Vector3d(1.5, -0.5, 0.25));
  EXPECT_EQ(b.physics.integrator, physics::Integrator::kRk4);
  EXPECT_DOUBLE_EQ(b.physics.crash_speed_mps, 2.5);
  EXPECT_DOUBLE_EQ(b.control.takeoff_height_m, 4.5);
  EXPECT_DOUBLE_EQ(b.control.land_speed_mps, 0.3);
  ASSERT_EQ(b.vehicles.size(), 2u);
  EXPECT_EQ(b.vehicles[0].name, "drone0");
  EXPECT_EQ(b.vehicles[1].name, "second");
  EXPECT_EQ(b.vehicles[1].airframe, "racer");
  EXPECT_EQ(b.vehicles[1].start_m, (std::array<double, 3>{1.0, 2.0, 3.0}));
  EXPECT_DOUBLE_EQ(b.vehicles[1].start_yaw_deg, 33.0);
  EXPECT_TRUE(b.vehicles[1].camera.enabled);
  EXPECT_FALSE(b.vehicles[0].camera.enabled);
  EXPECT_EQ(b.vehicles[1].camera.width, 64);
  EXPECT_DOUBLE_EQ(b.vehicles[1].camera.pitch_deg, 12.5);
  EXPECT_EQ(b.vehicles[1].camera.offset_m, (std::array<double, 3>{0.2, 0.1, -0.05}));
  // And writing what was read gives the same text (nothing added or reordered).
  EXPECT_EQ(config::ToTomlString(b), toml);
}

TEST(Settings, UnknownKeyNamesFileKeyAndLine) {
  counterswarm::testing::TempDir dir;
  const auto path = Write(dir, "seed = 1\n[map]\nname = \"blocks\"\nnum_blokcs = 3\n");
  const std::string e = LoadError(path);
  EXPECT_NE(e.find(path.string() + ":4"), std::string::npos) << e;
  EXPECT_NE(e.find("map.num_blokcs"), std::string::npos) << e;
}

TEST(Settings, WrongTypeNamesFileKeyAndLine) {
  counterswarm::testing::TempDir dir;
  const auto path = Write(dir,
                          "[[vehicles]]\nname = \"a\"\n[vehicles.camera]\nwidth = \"wide\"\n");
  const std::string e = LoadError(path);
  EXPECT_NE(e.find(path.string() + ":4"), std::string::npos) << e;
  EXPECT_NE(e.find("vehicles[0].camera.width"), std::string::npos) << e;
}

TEST(Settings, SyntaxErrorNamesFileAndLine) {
  counterswarm::testing::TempDir dir;
  const auto path = Write(dir, "seed = 1\n[map\n");
  const std::string e = LoadError(path);
  EXPECT_NE(e.find(path.string() + ":2"), std::string::npos) << e;
}

TEST(Settings, OutOfRangeValuesAreErrorsNamingTheKey) {
  counterswarm::testing::TempDir dir;
  EXPECT_NE(LoadError(Write(dir, "[map]\nname = \"forest\"\n")).find("map.name"),
            std::string::npos);
  EXPECT_NE(LoadError(Write(dir, "threads = 0\n")).find("threads"), std::string::npos);
  EXPECT_NE(LoadError(Write(dir, "[[vehicles]]\n[vehicles.camera]\nfov_deg = 0.0\n"))
                .find("camera.fov_deg"),
            std::string::npos);
  EXPECT_NE(LoadError(dir.path() / "missing.toml").find("missing.toml"), std::string::npos);
  // A vehicle that starts inside a box or outside the bounds is an error naming it.
  WorldSettings high;
  high.map.name = "empty";
  high.vehicles.push_back(VehicleSettings{});
  high.vehicles[1].name = "high";
  high.vehicles[1].start_m = {0, 5, 500};  // above map.bounds_max_m z = 80
  const std::string out = ErrorOf([&] { World w(high); });
  EXPECT_NE(out.find("vehicle 'high'"), std::string::npos) << out;
  EXPECT_NE(out.find("outside the world bounds"), std::string::npos) << out;
  WorldSettings boxed;
  boxed.vehicles[0].name = "boxed";
  const physics::Scene scene = BuildMap(boxed.map);
  const physics::Box& b0 = scene.boxes.at(0);
  boxed.vehicles[0].start_m = {0.5 * (b0.min_W.x() + b0.max_W.x()), 0.5 * (b0.min_W.y() + b0.max_W.y()), 0};
  const std::string in_box = ErrorOf([&] { World w(boxed); });
  EXPECT_NE(in_box.find("vehicle 'boxed'"), std::string::npos) << in_box;
  EXPECT_NE(in_box.find("box 0"), std::string::npos) << in_box;
  // An unknown airframe is reported when the world is built, listing the known ones.
  WorldSettings s;
  s.vehicles[0].airframe = "blimp";
  const std::string airframe = ErrorOf([&] { World w(s); });
  EXPECT_NE(airframe.find("blimp"), std::string::npos) << airframe;
  EXPECT_NE(airframe.find("generic_quad"), std::string::npos) << airframe;
}

// Range errors name the file and line of the key (as unknown keys and wrong types do), or
// --set when an override gave the value; absurd values are refused (issue 10 section 4).
TEST(Settings, RangeErrorsNameFileLineAndKey) {
  counterswarm::testing::TempDir dir;
  const auto wind = Write(dir, "seed = 1\n[physics]\nwind_mps = [1e6, 0.0, 0.0]\n");
  const std::string w = LoadError(wind);
  EXPECT_NE(w.find(wind.string() + ":3: physics.wind_mps entries must be within"), std::string::npos) << w;
  const std::string gain = LoadError(Write(dir, "[control.rate]\np = [1e9, 0.25, 0.25]\n"));
  EXPECT_NE(gain.find("settings.toml:2: control.rate.p entries must be in [0, 10]"), std::string::npos)
      << gain;
  const std::string yaw = LoadError(Write(
      dir, "[[vehicles]]\nname = \"a\"\n[[vehicles]]\nname = \"b\"\nstart_m = [3.0, 0.0, 0.0]\n"
           "start_yaw_deg = 1e300\n"));
  EXPECT_NE(yaw.find("settings.toml:6: vehicles[1]: vehicle 'b': start_yaw_deg must be in [-360, 360]"),
            std::string::npos) << yaw;
  const std::string threads = LoadError(Write(dir, "seed = 2\nthreads = 0\n"));
  EXPECT_NE(threads.find("settings.toml:2: threads"), std::string::npos) << threads;
  const std::string camera =
      LoadError(Write(dir, "[[vehicles]]\n[vehicles.camera]\nenabled = true\nfov_deg = 0.0\n"));
  EXPECT_NE(camera.find("settings.toml:4: vehicles[0]: camera.fov_deg"), std::string::npos) << camera;
  // The value came from an override, not from the file: --set is named, not a line.
  const std::string set = ErrorOf(
      [&] { LoadWorldSettings(Write(dir, "seed = 1\n"), {"control.velocity.z_p=1e9"}); });
  EXPECT_EQ(set.rfind("--set: control.velocity.z_p must be in [0, 100]", 0), 0u) << set;
  // Gains and wind within their ranges load.
  EXPECT_EQ(LoadError(Write(dir, "[physics]\nwind_mps = [50.0, -50.0, 0.0]\n[control.rate]\np = [10.0, 0.0, 1.0]\n")),
            "");
}

// Bodies overlapping at the start would "crash" at t = 0: refused (by counterswarm fly and
// RunFly, through World::CheckNoDroneOverlaps), naming both vehicles.
TEST(Settings, OverlappingStartsAreRefused) {
  WorldSettings s;
  s.map.name = "empty";
  s.vehicles.push_back(VehicleSettings{});
  s.vehicles[1].name = "b";
  const std::string e = ErrorOf([&] { World(s).CheckNoDroneOverlaps(); });
  EXPECT_NE(e.find("vehicles 'drone0' and 'b' start 0 m apart: their collision spheres overlap"),
            std::string::npos) << e;
  s.vehicles[1].start_m = {3.0, 0.0, 0.0};
  EXPECT_EQ(ErrorOf([&] { World(s).CheckNoDroneOverlaps(); }), "");
  s.vehicles[1].start_m = {0.0, 0.0, 0.0};
  s.drone_collisions = false;  // without drone collisions they pass through each other
  EXPECT_EQ(ErrorOf([&] { World(s).CheckNoDroneOverlaps(); }), "");
  // RunFly refuses them before it writes anything.
  FlyConfig cfg;
  cfg.world = s;
  cfg.world.drone_collisions = true;
  counterswarm::testing::TempDir dir;
  EXPECT_NE(ErrorOf([&] { RunFly(cfg, dir.path() / "run"); }).find("collision spheres overlap"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "run"));
}


// The [sensors] section (docs/sensors.md): AirSim's keys, strict like every other section.
TEST(Settings, SensorsSectionParsesAndErrorsNameFileLineAndKey) {
  counterswarm::testing::TempDir dir;
  const WorldSettings s = LoadWorldSettings(Write(dir, R"(
[sensors]
noise = false
origin_latitude_deg = 37.87
[sensors.imu]
enabled = true
angular_random_walk = 0.5
[sensors.gps]
enabled = true
update_latency = 0.1
[sensors.barometer]
drift_model = "gauss_markov"
[sensors.magnetometer]
field_gauss = [0.2, 0.0, -0.4]
)"));
  EXPECT_FALSE(s.sensors.noise);
  EXPECT_EQ(s.sensors.origin_latitude_deg, 37.87);
  EXPECT_TRUE(s.sensors.imu.enabled);
  EXPECT_EQ(s.sensors.imu.angular_random_walk, 0.5);
  EXPECT_TRUE(s.sensors.gps.enabled);
  EXPECT_EQ(s.sensors.gps.update_latency, 0.1);
  EXPECT_FALSE(s.sensors.barometer.enabled);
  EXPECT_EQ(s.sensors.barometer.drift_model, "gauss_markov");
  EXPECT_EQ(s.sensors.magnetometer.field_gauss, (std::array<double, 3>{0.2, 0.0, -0.4}));
  EXPECT_FALSE(LoadWorldSettings(Write(dir, "")).sensors.any_enabled()) << "sensors are opt-in";
  // Round trip.
  EXPECT_EQ(config::ToTomlString(config::FromString<WorldSettings>(config::ToTomlString(s))),
            config::ToTomlString(s));
  // Unknown key, range error, bad choice: each names the file, the line and the key.
  const auto unknown = Write(dir, "seed = 1\n[sensors.imu]\nenabled = true\narw = 0.3\n");
  const std::string u = LoadError(unknown);
  EXPECT_NE(u.find(unknown.string() + ":4"), std::string::npos) << u;
  EXPECT_NE(u.find("sensors.imu.arw"), std::string::npos) << u;
  const std::string rate = LoadError(Write(dir, "[sensors.gps]\nenabled = true\nupdate_frequency = -5.0\n"));
  EXPECT_NE(rate.find("settings.toml:3: sensors.gps.update_frequency must be in (0, 10000] Hz"),
            std::string::npos)
      << rate;
  const std::string drift = LoadError(Write(dir, "[sensors.barometer]\ndrift_model = \"brownian\"\n"));
  EXPECT_NE(drift.find("sensors.barometer.drift_model must be one of airsim, gauss_markov"),
            std::string::npos)
      << drift;
  const std::string type = LoadError(Write(dir, "[sensors]\nnoise = 1\n"));
  EXPECT_NE(type.find("sensors.noise"), std::string::npos) << type;
}

}  // namespace
}  // namespace counterswarm::world
