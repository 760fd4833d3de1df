#include "counterswarm/env/perimeter/perimeter_config.h"

#include <cmath>

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "counterswarm/env/perimeter/perimeter_arena.h"
#include "support/error_of.h"

namespace counterswarm::env::perimeter {
namespace {

std::string ErrorOf(const std::vector<std::string>& overrides) {
  return testing::ErrorOf([&] { config::FromOverrides<PerimeterConfig>(overrides); });
}

TEST(PerimeterConfig, DefaultsReproduceThesisSetUp) {
  PerimeterConfig c;
  EXPECT_NO_THROW(c.Validate());
  EXPECT_EQ(c.num_defenders, 10);
  EXPECT_EQ(c.num_attackers, 10);
  EXPECT_DOUBLE_EQ(c.spawn_distance_m, 20.0);
  EXPECT_DOUBLE_EQ(c.EffectiveSpawnDistance(), 20.0);  // no growth at 10 v 10
  EXPECT_DOUBLE_EQ(c.rewards.interdiction, 5.0);
  EXPECT_DOUBLE_EQ(c.rewards.tick, -0.005);
  EXPECT_DOUBLE_EQ(c.rewards.win, 100.0);
  EXPECT_DOUBLE_EQ(c.rewards.loss, -100.0);
  EXPECT_EQ(c.attackers.strategy, "straight");
  EXPECT_NEAR(c.StepLength(), c.max_speed_mps * c.dt_s, 1e-12);
}

TEST(PerimeterConfig, SpawnRadiusKeepsDensityConstant) {
  PerimeterConfig c;
  for (int n : {1, 10, 100, 1000, 10000}) {
    const double r = c.SpawnRadius(n);
    const double density = n / (M_PI * r * r);
    EXPECT_NEAR(density, 1.0 / (M_PI * c.spawn_radius_per_sqrt_agent_m * c.spawn_radius_per_sqrt_agent_m),
                1e-9)
        << n;
  }
}

TEST(PerimeterConfig, SpawnDistanceGrowsForHugeSwarms) {
  PerimeterConfig c;
  c.num_attackers = 1000;
  c.region_radius_m = 5.0;  // > r_D = 3.16 at 10 defenders: the region edge binds
  EXPECT_DOUBLE_EQ(c.EffectiveSpawnDistance(),
                   c.region_radius_m + c.spawn_clearance_m + c.SpawnRadius(1000));
  c.num_defenders = 1000;  // now the defenders' disc (31.6 m) is
  EXPECT_DOUBLE_EQ(c.EffectiveSpawnDistance(), 2 * c.SpawnRadius(1000) + c.spawn_clearance_m);
  c.num_defenders = c.num_attackers = 28;  // still the thesis 20 m
  EXPECT_DOUBLE_EQ(c.EffectiveSpawnDistance(), 20.0);
}

TEST(PerimeterConfig, RegionCanScaleWithTheSwarm) {
  PerimeterConfig c;
  c.num_defenders = 1000;
  EXPECT_DOUBLE_EQ(c.RegionRadius(), 3.0);  // fixed by default
  c.region_reference_defenders = 10;
  EXPECT_NEAR(c.RegionRadius(), 30.0, 1e-12);
  c.num_defenders = 10;
  EXPECT_DOUBLE_EQ(c.RegionRadius(), 3.0);
  c.region_reference_defenders = -1;
  EXPECT_THROW(c.Validate(), Error);
}

TEST(PerimeterConfig, BadInputIsAClearError) {
  EXPECT_NE(ErrorOf({"num_attackers=0"}).find("num_attackers must be in [1"), std::string::npos);
  EXPECT_NE(ErrorOf({"num_defenders=-3"}).find("num_defenders"), std::string::npos);
  EXPECT_NE(ErrorOf({"region_radius_m=-1"}).find("region_radius_m must be > 0 m, got -1"),
            std::string::npos);
  EXPECT_NE(ErrorOf({"interdiction_radius_m=0"}).find("interdiction_radius_m"), std::string::npos);
  EXPECT_NE(ErrorOf({"dt_s=0"}).find("dt_s"), std::string::npos);
  EXPECT_NE(ErrorOf({"max_speed_mps=-2"}).find("max_speed_mps"), std::string::npos);
  EXPECT_NE(ErrorOf({"max_ticks=0"}).find("max_ticks"), std::string::npos);
  EXPECT_NE(ErrorOf({"observation.sensing_radius_m=-1"}).find("sensing_radius_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf({"observation.max_foes=-1"}).find("max_foes"), std::string::npos);
  EXPECT_NE(ErrorOf({"attackers.strategy=zigzag"}).find("straight, spread, swerve; got 'zigzag'"),
            std::string::npos);
  EXPECT_NE(ErrorOf({"attackers.spread_angle_deg=270"}).find("spread_angle_deg"),
            std::string::npos);
  EXPECT_NE(ErrorOf({"rewards.win=nan"}).find("rewards"), std::string::npos);
  EXPECT_NE(ErrorOf({"no_such_key=1"}).find("no_such_key"), std::string::npos);
  EXPECT_EQ(ErrorOf({"num_attackers=3", "attackers.strategy=swerve"}), "");
}

TEST(PerimeterConfig, TomlRoundTrip) {
  PerimeterConfig c;
  c.num_defenders = 7;
  c.observation.sensing_radius_m = 4.5;
  c.attackers.strategy = "spread";
  const auto back = config::FromString<PerimeterConfig>(config::ToTomlString(c));
  EXPECT_EQ(back.num_defenders, 7);
  EXPECT_DOUBLE_EQ(back.observation.sensing_radius_m, 4.5);
  EXPECT_EQ(back.attackers.strategy, "spread");
}

TEST(PerimeterConfig, StrategyNames) {
  for (auto s : {AttackerStrategy::kStraight, AttackerStrategy::kSpread, AttackerStrategy::kSwerve})
    EXPECT_EQ(ParseAttackerStrategy(AttackerStrategyName(s)), s);
  EXPECT_THROW(ParseAttackerStrategy(""), Error);
}

TEST(PerimeterSpec, ShapesAt10v10AndWithLimits) {
  PerimeterConfig c;
  PerimeterSpec s = MakeSpec(c);
  EXPECT_EQ(s.max_mates, 9);
  EXPECT_EQ(s.max_foes, 10);
  EXPECT_EQ(s.flat_obs_dim(), 50);  // 2 + 9·2 + 10·3
  c.observation.max_mates = 4;
  c.observation.max_foes = 20;  // more than attackers: capped at A
  s = MakeSpec(c);
  EXPECT_EQ(s.max_mates, 4);
  EXPECT_EQ(s.max_foes, 10);
  c.num_attackers = 0;
  EXPECT_THROW(MakeSpec(c), Error);
}

}  // namespace
}  // namespace counterswarm::env::perimeter
