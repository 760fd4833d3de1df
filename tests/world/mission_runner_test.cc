#include "counterswarm/world/mission_runner.h"

#include <cmath>

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "counterswarm/physics/airframe.h"
#include "counterswarm/world/maps.h"
#include "support/error_of.h"

namespace counterswarm::world {
namespace {

World GroundWorld(std::vector<Eigen::Vector3d> starts, physics::Scene scene = {}) {
  World w(std::move(scene), physics::PhysicsParams{}, 1);
  for (const auto& p : starts) {
    const int id = w.AddDrone(physics::GenericQuad(), control::CascadeParams{}, {});
    w.PlaceDrone(id, p, 0.0, /*airborne=*/false);
  }
  return w;
}

void Fly(World* w, std::vector<MissionRunner>* runners, int max_ticks) {
  for (int t = 0; t < max_ticks; ++t) {
    bool done = true;
    for (auto& r : *runners) {
      r.Update();
      done = done && r.finished();
    }
    if (done) return;
    w->Step(1);
  }
}

TEST(MissionRunner, DefaultSquareCompletesForTwoDronesSideBySide) {
  World w = GroundWorld({{0, -1.5, 0}, {0, 1.5, 0}});
  std::vector<MissionRunner> runners;
  for (int i = 0; i < 2; ++i) runners.emplace_back(Mission{}, &w, i);
  Fly(&w, &runners, 180 * 50);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(runners[i].finished());
    EXPECT_TRUE(runners[i].completed()) << "drone " << i;
    ASSERT_EQ(runners[i].outcomes().size(), Mission{}.steps.size());
    for (const auto& o : runners[i].outcomes()) EXPECT_TRUE(o.succeeded) << o.action;
    EXPECT_TRUE(w.state(i).landed);
    EXPECT_FALSE(w.state(i).crashed);
  }
  // Frame "start": each drone comes home to its own start.
  EXPECT_NEAR(w.state(0).p_WB.y(), -1.5, 0.6);
  EXPECT_NEAR(w.state(1).p_WB.y(), 1.5, 0.6);
}

TEST(MissionRunner, StepsDoWhatTheySay) {
  World w = GroundWorld({{2, 3, 0}});
  Mission m = config::FromString<Mission>(R"(
frame = "world"
[[steps]]
action = "takeoff"
altitude_m = 2.0
[[steps]]
action = "yaw"
yaw_deg = 90.0
[[steps]]
action = "velocity"
velocity_mps = [1.5, 0.0, 0.0]
duration_s = 4.0
[[steps]]
action = "goto"
target_m = [6.0, 6.0, 3.0]
hold_yaw = true
yaw_deg = 180.0
tolerance_m = 0.3
)");
  std::vector<MissionRunner> r;
  r.emplace_back(m, &w, 0);
  // Run until the velocity step is active, check the headless heading.
  for (int t = 0; t < 4000 && r[0].current_step() < 2; ++t) {
    r[0].Update();
    w.Step(1);
  }
  ASSERT_EQ(r[0].current_step(), 2u);
  EXPECT_NEAR(w.state(0).p_WB.z(), 2.0, 0.5);
  for (int t = 0; t < 150; ++t) {
    r[0].Update();
    w.Step(1);
  }
  EXPECT_NEAR(w.state(0).v_WB.x(), 1.5, 0.3);
  EXPECT_NEAR(w.Sense(0).euler_rpy.z(), 3.14159265 / 2, 0.1) << "heading held while flying +x";
  Fly(&w, &r, 3000);
  EXPECT_TRUE(r[0].completed());
  EXPECT_LT((w.state(0).p_WB - Eigen::Vector3d(6, 6, 3)).norm(), 0.3);
  EXPECT_NEAR(std::abs(w.Sense(0).euler_rpy.z()), 3.14159265, 0.15);
  EXPECT_NEAR(r[0].outcomes()[2].end_s - r[0].outcomes()[2].start_s, 4.0, 0.03);
}

TEST(MissionRunner, TimeoutFailsTheStepButTheMissionGoesOn) {
  World w = GroundWorld({{0, 0, 0}});
  Mission m = config::FromString<Mission>(R"(
[[steps]]
action = "takeoff"
altitude_m = 3.0
timeout_s = 0.5
[[steps]]
action = "land"
)");
  std::vector<MissionRunner> r;
  r.emplace_back(m, &w, 0);
  Fly(&w, &r, 5000);
  ASSERT_TRUE(r[0].finished());
  EXPECT_TRUE(r[0].outcomes()[0].timed_out);
  EXPECT_FALSE(r[0].outcomes()[0].succeeded);
  EXPECT_TRUE(r[0].outcomes()[1].succeeded);
  EXPECT_FALSE(r[0].completed());
}

TEST(MissionRunner, CrashIntoABoxEndsTheMissionAsFailed) {
  physics::Scene scene;
  physics::Box box;
  box.min_W = {6, -5, 0};
  box.max_W = {8, 5, 10};
  scene.boxes.push_back(box);
  World w = GroundWorld({{0, 0, 0}}, scene);
  Mission m = config::FromString<Mission>(R"(
[[steps]]
action = "takeoff"
[[steps]]
action = "velocity"
velocity_mps = [6.0, 0.0, 0.0]
duration_s = 5.0
[[steps]]
action = "land"
)");
  std::vector<MissionRunner> r;
  r.emplace_back(m, &w, 0);
  int crashes = 0;
  for (int t = 0; t < 3000 && !r[0].finished(); ++t) {
    r[0].Update();
    w.Step(1);
    for (const auto& e : w.events()) crashes += e.kind == WorldEvent::Kind::kCrash;
  }
  EXPECT_GE(crashes, 1);
  EXPECT_TRUE(r[0].finished());
  EXPECT_FALSE(r[0].completed());
  EXPECT_FALSE(r[0].outcomes()[2].succeeded);
}

// A goto target outside the world bounds could never be reached: refused when the runner
// is made (counterswarm fly makes them before anything is written), not timed out.
TEST(MissionRunner, GotoTargetOutsideTheBoundsIsRefused) {
  MapConfig map;
  map.name = "empty";  // bounds [-100, -100, -5]..[100, 100, 80] m
  World w = GroundWorld({{0, 0, 0}}, BuildMap(map));
  Mission m;
  m.frame = "world";
  m.steps.resize(2);
  m.steps[0].action = "takeoff";
  m.steps[1].action = "goto";
  m.steps[1].target_m = {1e4, 0, 3};
  const std::string e = testing::ErrorOf([&] { MissionRunner r(m, &w, 0); });
  EXPECT_NE(e.find("mission step 1 (steps[1]): goto target (10000, 0, 3) m of drone 'drone0' lies "
                   "outside the world bounds"), std::string::npos) << e;
  m.steps[1].target_m = {50, 0, 90};  // above bounds_max z = 80
  EXPECT_NE(testing::ErrorOf([&] { MissionRunner r(m, &w, 0); }).find("outside the world bounds"),
            std::string::npos);
  m.steps[1].target_m = {50, -50, 30};
  EXPECT_EQ(testing::ErrorOf([&] { MissionRunner r(m, &w, 0); }), "");
  // Frame "start": the target is an offset from the drone's start.
  w.PlaceDrone(0, Eigen::Vector3d(60, 0, 0), 0.0, /*airborne=*/false);
  m.frame = "start";
  EXPECT_NE(testing::ErrorOf([&] { MissionRunner r(m, &w, 0); }).find("goto target (110, -50, "),
            std::string::npos);
}

}  // namespace
}  // namespace counterswarm::world
