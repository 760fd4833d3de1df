#include "counterswarm/world/mission.h"

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "support/error_of.h"
#include "support/temp_dir.h"

namespace counterswarm::world {
namespace {

TEST(Mission, DefaultValidatesAndEndsWithLanding) {
  Mission m;
  EXPECT_NO_THROW(m.Validate());
  ASSERT_GE(m.steps.size(), 3u);
  EXPECT_EQ(m.steps.front().action, "takeoff");
  EXPECT_EQ(m.steps.back().action, "land");
}

TEST(Mission, CommittedSquareEqualsBuiltInDefault) {
  const Mission file =
      config::FromFile<Mission>(std::string(CS_SOURCE_DIR) + "/configs/missions/square.toml");
  const Mission def;
  EXPECT_EQ(config::ToTomlString(file), config::ToTomlString(def));
}

TEST(Mission, ParsesStepsFromToml) {
  const Mission m = config::FromString<Mission>(R"(
name = "t"
frame = "world"
[[steps]]
action = "takeoff"
altitude_m = 2.0
[[steps]]
action = "velocity"
velocity_mps = [1.0, 0.0, 0.0]
duration_s = 4.0
)");
  ASSERT_EQ(m.steps.size(), 2u);
  EXPECT_EQ(m.frame, "world");
  EXPECT_DOUBLE_EQ(m.steps[0].altitude_m, 2.0);
  EXPECT_DOUBLE_EQ(m.steps[1].velocity_mps[0], 1.0);
  EXPECT_DOUBLE_EQ(m.steps[1].duration_s, 4.0);
}

std::string ErrorOf(const std::string& text) {
  return testing::ErrorOf([&] { config::FromString<Mission>(text, "mission.toml"); });
}

TEST(Mission, BadScriptsNameStepKeyAndLine) {
  const std::string unknown = ErrorOf("[[steps]]\naction = \"goto\"\nspeed = 3.0\n");
  EXPECT_NE(unknown.find("mission.toml:3"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("steps[0].speed"), std::string::npos) << unknown;
  const std::string action = ErrorOf("[[steps]]\naction = \"flip\"\n");
  EXPECT_NE(action.find("flip"), std::string::npos) << action;
  EXPECT_NE(action.find("step 0"), std::string::npos) << action;
  const std::string type = ErrorOf("[[steps]]\naction = \"hover\"\nduration_s = \"long\"\n");
  EXPECT_NE(type.find("duration_s"), std::string::npos) << type;
  EXPECT_NE(type.find(":3"), std::string::npos) << type;
  EXPECT_NE(ErrorOf("frame = \"moon\"\n").find("frame"), std::string::npos);
  EXPECT_NE(ErrorOf("steps = []\n").find("no steps"), std::string::npos);
}

// A mission file that lists no steps (an empty file included) is an error naming the file,
// never the built-in square in its place (issue 10 section 4).
TEST(Mission, FileWithoutStepsIsAnErrorNamingIt) {
  counterswarm::testing::TempDir dir;
  const auto named = dir.Write("named.toml", "name = \"nothing\"\nframe = \"world\"\n");
  const std::string e = testing::ErrorOf([&] { LoadMission(named); });
  EXPECT_EQ(e.rfind(named.string() + ": mission has no steps", 0), 0u) << e;
  const auto empty = dir.Write("empty.toml", "");
  const std::string e2 = testing::ErrorOf([&] { LoadMission(empty); });
  EXPECT_EQ(e2.rfind(empty.string() + ": mission has no steps", 0), 0u) << e2;
  const Mission square = LoadMission(std::string(CS_SOURCE_DIR) + "/configs/missions/square.toml");
  const Mission def;
  EXPECT_EQ(config::ToTomlString(square), config::ToTomlString(def));
}

// Range errors of a mission file name FILE:LINE; absurd targets and headings are refused.
TEST(Mission, RangeErrorsNameTheLine) {
  counterswarm::testing::TempDir dir;
  const auto far = dir.Write(
      "far.toml", "[[steps]]\naction = \"takeoff\"\n[[steps]]\naction = \"goto\"\ntarget_m = [1e300, 0.0, 3.0]\n");
  const std::string e = testing::ErrorOf([&] { LoadMission(far); });
  EXPECT_EQ(e.rfind(far.string() + ":5: mission step 1 (steps[1]): target_m entries must be finite "
                                   "and within", 0), 0u) << e;
  EXPECT_NE(ErrorOf("[[steps]]\naction = \"goto\"\ntarget_m = [1e6, 0.0, 3.0]\n").find("target_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[[steps]]\naction = \"yaw\"\nyaw_deg = 1e300\n").find("yaw_deg must be in [-360, 360]"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("[[steps]]\naction = \"yaw\"\nyaw_deg = -360.0\n"), "");
}

}  // namespace
}  // namespace counterswarm::world
