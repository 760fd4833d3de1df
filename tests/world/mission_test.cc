#include "counterswarm/world/mission.h"

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "support/error_of.h"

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

}  // namespace
}  // namespace counterswarm::world
