#include "counterswarm/world/settings.h"

#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "../io/test_dir.h"
#include "counterswarm/common/config.h"
#include "counterswarm/world/world.h"

namespace counterswarm::world {
namespace {

std::filesystem::path Write(const std::filesystem::path& dir, const std::string& text) {
  const auto path = dir / "settings.toml";
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const std::filesystem::path& path) {
  try {
    LoadWorldSettings(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Settings, EmptyFileGivesTheDefaults) {
  counterswarm::testing::TempDir dir;
  const WorldSettings s = LoadWorldSettings(Write(dir.path(), ""));
  EXPECT_EQ(s.map.name, "blocks");
  ASSERT_EQ(s.vehicles.size(), 1u);
  EXPECT_EQ(s.vehicles[0].airframe, "generic_quad");
  EXPECT_DOUBLE_EQ(s.physics.substep_s, 0.002);
  EXPECT_EQ(s.physics.substeps_per_tick, 10);
}

TEST(Settings, ParsesVehiclesMapPhysicsAndCamera) {
  counterswarm::testing::TempDir dir;
  const auto path = Write(dir.path(), R"(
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

TEST(Settings, ResolvedSettingsRoundTrip) {
  WorldSettings s;
  s.vehicles.push_back(VehicleSettings{});
  s.vehicles[1].name = "second";
  s.map.num_blocks = 3;
  const WorldSettings back = config::FromString<WorldSettings>(config::ToTomlString(s));
  EXPECT_EQ(config::ToTomlString(back), config::ToTomlString(s));
}

TEST(Settings, UnknownKeyNamesFileKeyAndLine) {
  counterswarm::testing::TempDir dir;
  const auto path = Write(dir.path(), "seed = 1\n[map]\nname = \"blocks\"\nnum_blokcs = 3\n");
  const std::string e = LoadError(path);
  EXPECT_NE(e.find(path.string() + ":4"), std::string::npos) << e;
  EXPECT_NE(e.find("map.num_blokcs"), std::string::npos) << e;
}

TEST(Settings, WrongTypeNamesFileKeyAndLine) {
  counterswarm::testing::TempDir dir;
  const auto path = Write(dir.path(),
                          "[[vehicles]]\nname = \"a\"\n[vehicles.camera]\nwidth = \"wide\"\n");
  const std::string e = LoadError(path);
  EXPECT_NE(e.find(path.string() + ":4"), std::string::npos) << e;
  EXPECT_NE(e.find("vehicles[0].camera.width"), std::string::npos) << e;
}

TEST(Settings, SyntaxErrorNamesFileAndLine) {
  counterswarm::testing::TempDir dir;
  const auto path = Write(dir.path(), "seed = 1\n[map\n");
  const std::string e = LoadError(path);
  EXPECT_NE(e.find(path.string() + ":2"), std::string::npos) << e;
}

TEST(Settings, OutOfRangeValuesAreErrorsNamingTheKey) {
  counterswarm::testing::TempDir dir;
  EXPECT_NE(LoadError(Write(dir.path(), "[map]\nname = \"forest\"\n")).find("map.name"),
            std::string::npos);
  EXPECT_NE(LoadError(Write(dir.path(), "threads = 0\n")).find("threads"), std::string::npos);
  EXPECT_NE(LoadError(Write(dir.path(), "[[vehicles]]\n[vehicles.camera]\nfov_deg = 0.0\n"))
                .find("camera.fov_deg"),
            std::string::npos);
  EXPECT_NE(LoadError(dir.path() / "missing.toml").find("missing.toml"), std::string::npos);
  // A vehicle that starts inside a box or outside the bounds is an error naming it.
  WorldSettings inside;
  inside.map.name = "empty";
  inside.vehicles[0].start_m = {0, 0, 500};
  EXPECT_THROW(World{inside}, Error);
  WorldSettings boxed;
  boxed.vehicles[0].name = "boxed";
  const physics::Scene scene = BuildMap(boxed.map);
  const physics::Box& b0 = scene.boxes.at(0);
  boxed.vehicles[0].start_m = {0.5 * (b0.min_W.x() + b0.max_W.x()), 0.5 * (b0.min_W.y() + b0.max_W.y()), 0};
  try {
    World w(boxed);
    FAIL() << "expected an error";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("'boxed'"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("box 0"), std::string::npos) << err.what();
  }
  // An unknown airframe is reported when the world is built, listing the known ones.
  WorldSettings s;
  s.vehicles[0].airframe = "blimp";
  try {
    World w(s);
    FAIL() << "expected an error";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("blimp"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace counterswarm::world
