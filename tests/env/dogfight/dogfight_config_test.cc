// The dogfight env's config (issue 11): the thesis defaults, the generational table and its
// row selection, both shaping schedules at their breakpoints (ShapingAlpha), TOML loading
// (arrays of tables, round trip) and every bad input a clear Error naming its key.
#include "counterswarm/env/dogfight/dogfight_config.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "support/error_of.h"

namespace counterswarm::env::dogfight {
namespace {

using counterswarm::testing::ErrorOf;

constexpr auto npos = std::string::npos;

TEST(DogfightConfig, DefaultsAreTheThesisSetUp) {
  const DogfightConfig c;
  EXPECT_NO_THROW(c.Validate());
  EXPECT_EQ(c.airframe, "generic_quad");
  EXPECT_NEAR(c.tick_s(), 0.02, 1e-12);  // 50 Hz
  EXPECT_EQ(c.max_ticks(), 1500);
  EXPECT_EQ(c.spawn_cube_m, 20.0);
  EXPECT_EQ(c.spawn_height_m, 40.0);
  EXPECT_EQ(c.action.max_delta_speed_mps, 0.2);
  EXPECT_NEAR(c.action.max_delta_yaw_rad, 5.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(c.shaping.scale, 0.001);
  EXPECT_EQ(c.shaping.gamma, 0.99);
  EXPECT_EQ(c.shaping.anneal_start_step, 1'500'000);
  EXPECT_EQ(c.shaping.anneal_length_steps, 200'000);
  EXPECT_EQ(c.shaping.last_generation, 1);
  // Table 2.2.
  ASSERT_EQ(c.generations.size(), 5u);
  const double distance[5] = {100, 70, 60, 60, 60};
  const int health[5] = {3, 3, 4, 5, 7};
  for (int g = 0; g < 5; ++g) {
    EXPECT_EQ(c.generations[g].termination_distance_m, distance[g]) << g;
    EXPECT_EQ(c.generations[g].health, health[g]) << g;
    EXPECT_EQ(c.generations[g].cone_length_m, 15.0);
    EXPECT_EQ(c.generations[g].cone_radius_m, 4.0);
    EXPECT_EQ(c.generations[g].spawn_separation_m, 25.0);
  }
}

TEST(DogfightConfig, RowSelectsTheGenerationAndHoldsTheLastRowPastTheTable) {
  const DogfightConfig c;
  EXPECT_EQ(c.Row(1).termination_distance_m, 100.0);
  EXPECT_EQ(c.Row(2).termination_distance_m, 70.0);
  EXPECT_EQ(c.Row(2).health, 3);
  EXPECT_EQ(c.Row(3).health, 4);
  EXPECT_EQ(c.Row(4).health, 5);
  EXPECT_EQ(c.Row(5).health, 7);
  EXPECT_EQ(c.Row(6).health, 7);
  EXPECT_EQ(c.Row(100).termination_distance_m, 60.0);
}

TEST(ShapingAlpha, LinearRampBreakpoints) {
  DogfightShapingConfig s;  // t' = 1.5 M, l = 200 k, reference 2 M
  const int64_t G = 2'000'000;
  EXPECT_EQ(ShapingAlpha(s, 1, 0, G), 1.0);
  EXPECT_EQ(ShapingAlpha(s, 1, 1'499'999, G), 1.0);
  EXPECT_EQ(ShapingAlpha(s, 1, 1'500'000, G), 1.0);
  EXPECT_NEAR(ShapingAlpha(s, 1, 1'550'000, G), 0.75, 1e-12);
  EXPECT_NEAR(ShapingAlpha(s, 1, 1'600'000, G), 0.5, 1e-12);
  EXPECT_NEAR(ShapingAlpha(s, 1, 1'699'999, G), 1.0 / 200'000, 1e-12);
  EXPECT_EQ(ShapingAlpha(s, 1, 1'700'000, G), 0.0);
  EXPECT_EQ(ShapingAlpha(s, 1, 1'999'999, G), 0.0);
  // Generation 2 and later: no shaping (thesis eq. 2.2's first case).
  EXPECT_EQ(ShapingAlpha(s, 2, 0, G), 0.0);
  EXPECT_EQ(ShapingAlpha(s, 5, 0, G), 0.0);
  s.last_generation = 2;
  EXPECT_EQ(ShapingAlpha(s, 2, 0, G), 1.0);
  s.last_generation = 0;
  EXPECT_EQ(ShapingAlpha(s, 1, 0, G), 0.0);
}

TEST(ShapingAlpha, LiteralFormReachesZeroAfterSqrtLSteps) {
  DogfightShapingConfig s;
  s.anneal = "literal";
  const int64_t G = 2'000'000;
  EXPECT_EQ(ShapingAlpha(s, 1, 1'499'999, G), 1.0);
  EXPECT_EQ(ShapingAlpha(s, 1, 1'500'000, G), 1.0);
  EXPECT_NEAR(ShapingAlpha(s, 1, 1'500'100, G), 1.0 - 10'000.0 / 200'000.0, 1e-12);  // 0.95
  EXPECT_NEAR(ShapingAlpha(s, 1, 1'500'447, G), 1.0 - 447.0 * 447.0 / 200'000.0, 1e-12);
  EXPECT_GT(ShapingAlpha(s, 1, 1'500'447, G), 0.0);
  EXPECT_EQ(ShapingAlpha(s, 1, 1'500'448, G), 0.0);  // 448² > 200 000
  EXPECT_EQ(ShapingAlpha(s, 1, 1'600'000, G), 0.0);  // linear would still give 0.5 here
  EXPECT_EQ(ShapingAlpha(s, 2, 0, G), 0.0);
}

TEST(ShapingAlpha, ScalesWithAShorterGenerationOnly) {
  DogfightShapingConfig s;
  // Half-length generation: t' = 750 k, l = 100 k.
  EXPECT_EQ(ShapingAlpha(s, 1, 749'999, 1'000'000), 1.0);
  EXPECT_NEAR(ShapingAlpha(s, 1, 800'000, 1'000'000), 0.5, 1e-12);
  EXPECT_EQ(ShapingAlpha(s, 1, 850'000, 1'000'000), 0.0);
  // A longer generation keeps the thesis's absolute steps.
  EXPECT_EQ(ShapingAlpha(s, 1, 1'499'999, 4'000'000), 1.0);
  EXPECT_NEAR(ShapingAlpha(s, 1, 1'600'000, 4'000'000), 0.5, 1e-12);
  // Literal, half-length: l = 100 k, zero after √100 000 ≈ 316 steps.
  s.anneal = "literal";
  EXPECT_GT(ShapingAlpha(s, 1, 750'316, 1'000'000), 0.0);
  EXPECT_EQ(ShapingAlpha(s, 1, 750'317, 1'000'000), 0.0);
}

TEST(DogfightConfig, LoadsAGenerationTableFromToml) {
  const DogfightConfig c = config::FromString<DogfightConfig>(R"(
generation = 2
cone_axis = "body"
[[generations]]
termination_distance_m = 80
health = 2
[[generations]]
termination_distance_m = 65
health = 6
cone_length_m = 12
cone_radius_m = 3
spawn_separation_m = 30
[shaping]
anneal = "literal"
[obs]
frame = "egocentric"
)", "test.toml");
  ASSERT_EQ(c.generations.size(), 2u);
  EXPECT_EQ(c.Row(1).termination_distance_m, 80.0);
  EXPECT_EQ(c.Row(1).health, 2);
  EXPECT_EQ(c.Row(1).cone_length_m, 15.0);  // row defaults
  EXPECT_EQ(c.Row(2).health, 6);
  EXPECT_EQ(c.Row(2).cone_radius_m, 3.0);
  EXPECT_EQ(c.Row(3).spawn_separation_m, 30.0);
  EXPECT_EQ(c.generation, 2);
  EXPECT_EQ(ParseConeAxis(c.cone_axis), ConeAxis::kBody);
  EXPECT_EQ(ParseAnnealForm(c.shaping.anneal), AnnealForm::kLiteral);
  EXPECT_EQ(ParseObsFrame(c.obs.frame), ObsFrame::kEgocentric);
  // Round trip through the resolved TOML.
  const DogfightConfig back =
      config::FromString<DogfightConfig>(config::ToTomlString(c), "resolved.toml");
  ASSERT_EQ(back.generations.size(), 2u);
  EXPECT_EQ(back.Row(2).cone_length_m, 12.0);
  EXPECT_EQ(back.obs.frame, "egocentric");
}

// The message of loading `toml` on top of the defaults ("" when it loads).
std::string LoadError(const std::string& toml) {
  return ErrorOf([&] { config::FromString<DogfightConfig>(toml, "bad.toml"); });
}

TEST(DogfightConfig, BadInputIsAClearErrorNamingTheKey) {
  EXPECT_EQ(LoadError(""), "");
  EXPECT_NE(LoadError("heath = 3").find("heath"), npos);  // unknown key
  EXPECT_NE(LoadError("[action]\nmax_sped_mps = 3").find("max_sped_mps"), npos);
  EXPECT_NE(LoadError("[[generations]]\nhealth = -1").find("generations[0].health must be in [1"),
            npos);
  EXPECT_NE(LoadError("[[generations]]\nhealth = 0").find("generations[0].health"), npos);
  EXPECT_NE(LoadError("[[generations]]\n[[generations]]\ncone_radius_m = 0")
                .find("generations[1].cone_radius_m must be > 0"),
            npos);
  EXPECT_NE(LoadError("[[generations]]\ncone_length_m = -2").find("generations[0].cone_length_m"),
            npos);
  EXPECT_NE(LoadError("generations = []").find("generations must have at least one row"), npos);
  EXPECT_NE(LoadError("[[generations]]\ntermination_distance_m = 50")
                .find("generations[0].termination_distance_m (50 m) must exceed the largest "
                      "spawn distance"),
            npos);
  EXPECT_NE(LoadError("[[generations]]\nspawn_separation_m = 10").find("may not overlap"), npos);
  EXPECT_NE(LoadError("cone_axis = \"up\"").find("cone_axis must be one of heading, body"), npos);
  EXPECT_NE(LoadError("[obs]\nframe = \"body\"").find("obs.frame must be one of world, egocentric"),
            npos);
  EXPECT_NE(LoadError("[obs]\nrelative_scale_m = 0").find("obs.relative_scale_m"), npos);
  EXPECT_NE(LoadError("[shaping]\nanneal = \"cosine\"").find("shaping.anneal must be one of"),
            npos);
  EXPECT_NE(LoadError("[shaping]\ngamma = 1.5").find("shaping.gamma must be in (0, 1]"), npos);
  EXPECT_NE(LoadError("[shaping]\nanneal_length_steps = 0").find("shaping.anneal_length_steps"),
            npos);
  EXPECT_NE(LoadError("[shaping]\nscale = -1").find("shaping.scale must be >= 0"), npos);
  EXPECT_NE(LoadError("[aim_shaping]\nscale = -1").find("aim_shaping.scale must be >= 0"), npos);
  EXPECT_NE(LoadError("[aim_shaping]\ngamma = 0").find("aim_shaping.gamma must be in (0, 1]"),
            npos);
  EXPECT_NE(LoadError("[action]\nmax_speed_mps = 0").find("action.max_speed_mps must be > 0"),
            npos);
  EXPECT_NE(LoadError("[action]\nmax_delta_speed_mps = -0.2").find("action.max_delta_speed_mps"),
            npos);
  EXPECT_NE(LoadError("[action]\nmax_delta_yaw_rad = 4").find("action.max_delta_yaw_rad must be in"),
            npos);
  EXPECT_NE(LoadError("[reward]\nwin = -1").find("reward.win must be > 0"), npos);
  EXPECT_NE(LoadError("[reward]\nloss = 5").find("reward.loss must be < 0"), npos);
  EXPECT_NE(LoadError("[reward]\ntime_penalty = -0.1").find("reward.time_penalty"), npos);
  EXPECT_NE(LoadError("generation = 0").find("generation must be >= 1"), npos);
  EXPECT_NE(LoadError("episode_s = 0.03").find("whole number"), npos);
  EXPECT_NE(LoadError("episode_s = -1").find("episode_s must be > 0"), npos);
  EXPECT_NE(LoadError("spawn_height_m = 5").find("spawn cubes"), npos);
  EXPECT_NE(LoadError("ceiling_m = 45").find("ceiling_m"), npos);
  EXPECT_NE(LoadError("arena_half_extent_m = 20").find("outside the arena"), npos);
  EXPECT_NE(LoadError("generation = \"two\"").find("generation"), npos);  // wrong type
}

}  // namespace
}  // namespace counterswarm::env::dogfight
