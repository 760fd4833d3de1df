#include "counterswarm/world/maps.h"

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "support/error_of.h"

namespace counterswarm::world {
namespace {

TEST(Maps, EmptyIsFlatGroundWithBounds) {
  MapConfig c;
  c.name = "empty";
  c.ground_z_m = 1.5;
  const physics::Scene s = BuildMap(c);
  EXPECT_TRUE(s.has_ground);
  EXPECT_DOUBLE_EQ(s.ground_z, 1.5);
  EXPECT_TRUE(s.boxes.empty());
  EXPECT_DOUBLE_EQ(s.bounds_max_W.z(), c.bounds_max_m[2]);
}

TEST(Maps, BlocksDeterministicPerSeed) {
  MapConfig c;
  const physics::Scene a = BuildMap(c);
  const physics::Scene b = BuildMap(c);
  ASSERT_EQ(a.boxes.size(), static_cast<size_t>(c.num_blocks));
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (size_t i = 0; i < a.boxes.size(); ++i) {
    EXPECT_EQ(a.boxes[i].min_W, b.boxes[i].min_W);
    EXPECT_EQ(a.boxes[i].max_W, b.boxes[i].max_W);
  }
  c.seed = 2;
  const physics::Scene other = BuildMap(c);
  ASSERT_EQ(other.boxes.size(), a.boxes.size());
  int same = 0;
  for (size_t i = 0; i < a.boxes.size(); ++i) same += other.boxes[i].min_W == a.boxes[i].min_W;
  EXPECT_LT(same, 2) << "a different seed must give a different field";
}

TEST(Maps, BlocksRespectClearAreaFieldGapsAndSizes) {
  for (uint64_t seed : {1, 7, 99}) {
    MapConfig c;
    c.seed = seed;
    const physics::Scene s = BuildMap(c);
    ASSERT_EQ(s.boxes.size(), static_cast<size_t>(c.num_blocks));
    for (size_t i = 0; i < s.boxes.size(); ++i) {
      const auto& b = s.boxes[i];
      EXPECT_GE(HorizontalDistanceToBox(b, 0, 0), c.clear_radius_m) << "box " << i;
      EXPECT_DOUBLE_EQ(b.min_W.z(), c.ground_z_m);
      const Eigen::Vector3d size = b.max_W - b.min_W;
      EXPECT_GE(size.x(), c.block_size_m[0]);
      EXPECT_LE(size.x(), c.block_size_m[1]);
      EXPECT_GE(size.z(), c.block_height_m[0]);
      EXPECT_LE(size.z(), c.block_height_m[1]);
      EXPECT_GE(b.min_W.x(), -c.field_half_extent_m);
      EXPECT_LE(b.max_W.y(), c.field_half_extent_m);
      for (size_t j = 0; j < i; ++j) {
        const auto& o = s.boxes[j];
        const double gx = std::max(o.min_W.x() - b.max_W.x(), b.min_W.x() - o.max_W.x());
        const double gy = std::max(o.min_W.y() - b.max_W.y(), b.min_W.y() - o.max_W.y());
        EXPECT_GE(std::max(gx, gy), c.min_gap_m) << "boxes " << i << " and " << j;
      }
    }
  }
}

TEST(Maps, HorizontalDistance) {
  physics::Box b;
  b.min_W = {1, 1, 0};
  b.max_W = {2, 3, 5};
  EXPECT_DOUBLE_EQ(HorizontalDistanceToBox(b, 1.5, 2), 0.0);
  EXPECT_DOUBLE_EQ(HorizontalDistanceToBox(b, -2, 2), 3.0);
  EXPECT_DOUBLE_EQ(HorizontalDistanceToBox(b, 5, 7), 5.0);
}

TEST(Maps, ContactPresetAirSimSetsAirSimsMaterial) {
  MapConfig c;
  c.name = "empty";
  physics::Scene s = BuildMap(c);
  EXPECT_DOUBLE_EQ(s.material.restitution, 0.2);
  EXPECT_FALSE(s.material.ground_lock);
  c.contact_preset = "airsim";
  s = BuildMap(c);
  EXPECT_DOUBLE_EQ(s.material.restitution, 0.55);
  EXPECT_DOUBLE_EQ(s.material.friction, 0.5);
  EXPECT_TRUE(s.material.ground_lock);
  c.contact_preset = "custom";
  c.ground_lock = true;
  EXPECT_TRUE(BuildMap(c).material.ground_lock);
  c.contact_preset = "bullet";
  const std::string msg = testing::ErrorOf([&] { BuildMap(c); });
  EXPECT_NE(msg.find("map.contact_preset"), std::string::npos) << msg;
}

TEST(Maps, BadConfigsAreErrors) {
  MapConfig c;
  c.name = "forest";
  EXPECT_THROW(BuildMap(c), Error);
  c = MapConfig{};
  c.block_size_m = {5, 1};
  EXPECT_THROW(BuildMap(c), Error);
  c = MapConfig{};
  c.num_blocks = 500;  // cannot fit into an 80 m square with 2 m gaps
  c.field_half_extent_m = 20;
  const std::string msg = testing::ErrorOf([&] { BuildMap(c); });
  EXPECT_NE(msg.find("could only place"), std::string::npos) << msg;
}

TEST(Maps, CustomBoxesComeFirstAndBlocksKeepTheirGapFromThem) {
  MapConfig c = config::FromString<MapConfig>(R"(
name = "blocks"
[[boxes]]
min_m = [25.0, 25.0, 0.0]
max_m = [40.0, 40.0, 10.0]
[[boxes]]
min_m = [-5.0, -5.0, 20.0]
max_m = [5.0, 5.0, 21.0]
)");
  const physics::Scene s = BuildMap(c);
  ASSERT_EQ(s.boxes.size(), 2u + static_cast<size_t>(c.num_blocks));
  EXPECT_EQ(s.boxes[0].min_W, Eigen::Vector3d(25, 25, 0));
  EXPECT_EQ(s.boxes[1].max_W, Eigen::Vector3d(5, 5, 21));
  for (size_t i = 2; i < s.boxes.size(); ++i) {
    const auto& b = s.boxes[i];
    const bool apart = b.max_W.x() + c.min_gap_m <= 25.0 || b.max_W.y() + c.min_gap_m <= 25.0;
    EXPECT_TRUE(apart) << "block " << i << " within min_gap_m of the custom box";
  }
  // Empty map + boxes: just the boxes.
  c.name = "empty";
  EXPECT_EQ(BuildMap(c).boxes.size(), 2u);
  // Bad boxes name their index and what is wrong.
  c.boxes[1].max_m = {5.0, -6.0, 21.0};
  EXPECT_NE(testing::ErrorOf([&] { c.Validate(); })
                .find("map.boxes[1]: min_m must be below max_m on every axis"),
            std::string::npos);
  c.boxes[1].max_m = {5.0, 5.0, std::nan("")};
  EXPECT_NE(testing::ErrorOf([&] { c.Validate(); }).find("finite"), std::string::npos);
  const std::string e = testing::ErrorOf([] {
    config::FromString<MapConfig>("[[boxes]]\nmin_m = [0.0, 0.0]\n", "scene.toml");
  });
  EXPECT_NE(e.find("boxes[0].min_m"), std::string::npos) << e;
}

}  // namespace
}  // namespace counterswarm::world
