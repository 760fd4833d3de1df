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
// Runs `steps` (TOML [[steps]] tables, frame "world") on one drone hovering at (0, 0, 10)
// in an empty world, until step `until` starts plus `extra_ticks`; returns the runner.
struct Flown {
  World world;
  std::vector<MissionRunner> runner;
};
Flown FlyFromHover(const std::string& steps, size_t until, int extra_ticks) {
  Flown f{GroundWorld({{0, 0, 0}}), {}};
  f.world.PlaceDrone(0, Eigen::Vector3d(0, 0, 10), 0.0, /*airborne=*/true);
  f.runner.emplace_back(config::FromString<Mission>("frame = \"world\"\n" + steps), &f.world, 0);
  MissionRunner& r = f.runner[0];
  for (int t = 0; t < 20000 && r.current_step() < until && !r.finished(); ++t) {
    r.Update();
    f.world.Step(1);
  }
  for (int t = 0; t < extra_ticks && !r.finished(); ++t) {
    r.Update();
    f.world.Step(1);
  }
  return f;
}

TEST(MissionRunner, EveryActionIsAKnownCommandMode) {
  EXPECT_EQ(MissionActions().size(), 15u);
  for (const std::string& a : MissionActions()) {
    MissionStep s;
    s.action = a;
    if (a == "path") s.waypoints_m = {1, 0, 3};
    EXPECT_NO_THROW(s.Validate()) << a;
  }
  MissionStep s;
  s.action = "loop";
  EXPECT_NE(testing::ErrorOf([&] { s.Validate(); }).find("takeoff, goto, path, altitude"),
            std::string::npos);
}

TEST(MissionRunner, MotorsAttitudeRatesAndFreeReachTheDrone) {
  // motors: equal signals well above hover climb; free: motors off, the drone falls.
  Flown m = FlyFromHover(R"(
[[steps]]
action = "motors"
motors = [0.8, 0.8, 0.8, 0.8]
duration_s = 1.0
[[steps]]
action = "free"
duration_s = 0.5
)", 1, 0);
  EXPECT_GT(m.world.state(0).p_WB.z(), 11.0);
  EXPECT_GT(m.world.state(0).v_WB.z(), 1.0);
  for (int t = 0; t < 25; ++t) m.runner[0].Update(), m.world.Step(1);
  EXPECT_EQ(m.world.command(0).mode, control::Mode::kMotors);
  EXPECT_LT(m.world.state(0).motor[0], 0.01);
  EXPECT_LT(m.world.state(0).v_WB.z(), -1.0) << "falling with the motors off";
  // attitude: pitch 10° forward (FLU: positive pitch tilts the nose down? the sign is the
  // cascade's: check the drone accelerates along ±x and not along y) at the hover signal.
  Flown a = FlyFromHover(R"(
[[steps]]
action = "attitude"
roll_deg = 10.0
duration_s = 1.0
)", 0, 40);
  EXPECT_EQ(a.world.command(0).mode, control::Mode::kAttitudeThrottle);
  EXPECT_NEAR(a.world.Sense(0).euler_rpy.x(), 10.0 * 3.14159265 / 180, 0.02);
  EXPECT_GT(std::abs(a.world.state(0).v_WB.y()), 0.5);
  EXPECT_NEAR(a.world.command(0).throttle,
              physics::HoverSignal(a.world.airframe(0),
                                   a.world.physics().DensityRatioAt(10.0)), 0.01);
  // rates: a yaw rate of 90°/s for 1 s turns the drone by about 90°.
  Flown r = FlyFromHover(R"(
[[steps]]
action = "rates"
yaw_rate_dps = 90.0
throttle = 0.6
duration_s = 3.0
)", 0, 100);
  EXPECT_EQ(r.world.command(0).mode, control::Mode::kRateThrottle);
  EXPECT_NEAR(r.world.state(0).w_WB_B.z(), 90.0 * 3.14159265 / 180, 0.1);
  EXPECT_NEAR(r.world.command(0).throttle, 0.6, 1e-12);
}

TEST(MissionRunner, VelocityModesYawRateAltitudeAndPath) {
  // velocity_body: 2 m/s forward while facing +y (turned to 90° first) flies along +y.
  Flown b = FlyFromHover(R"(
[[steps]]
action = "yaw"
yaw_deg = 90.0
[[steps]]
action = "velocity_body"
velocity_mps = [2.0, 0.0, 0.0]
duration_s = 3.0
)", 1, 100);
  EXPECT_NEAR(b.world.state(0).v_WB.y(), 2.0, 0.2);
  EXPECT_NEAR(b.world.state(0).v_WB.x(), 0.0, 0.2);
  // velocity_yaw_rate: flies +x while turning at 45°/s.
  Flown v = FlyFromHover(R"(
[[steps]]
action = "velocity_yaw_rate"
velocity_mps = [1.0, 0.0, 0.0]
yaw_rate_dps = 45.0
duration_s = 3.0
)", 0, 100);
  EXPECT_NEAR(v.world.state(0).v_WB.x(), 1.0, 0.2);
  EXPECT_NEAR(v.world.state(0).w_WB_B.z(), 45.0 * 3.14159265 / 180, 0.1);
  // yaw_rate: turns in place.
  Flown y = FlyFromHover(R"(
[[steps]]
action = "yaw_rate"
yaw_rate_dps = -30.0
duration_s = 3.0
)", 0, 100);
  EXPECT_NEAR(y.world.state(0).w_WB_B.z(), -30.0 * 3.14159265 / 180, 0.1);
  EXPECT_LT((y.world.state(0).p_WB - Eigen::Vector3d(0, 0, 10)).head<2>().norm(), 0.3);
  // altitude: climbs to 14 m holding xy; done there and slow.
  Flown z = FlyFromHover(R"(
[[steps]]
action = "altitude"
z_m = 14.0
tolerance_m = 0.2
)", 1, 0);
  ASSERT_TRUE(z.runner[0].finished());
  EXPECT_TRUE(z.runner[0].outcomes()[0].succeeded);
  EXPECT_NEAR(z.world.state(0).p_WB.z(), 14.0, 0.2);
  EXPECT_LT(z.world.state(0).v_WB.norm(), 0.3);
  EXPECT_LT(z.world.state(0).p_WB.head<2>().norm(), 0.3);
  // path: through three waypoints at 3 m/s, passing each within a metre, ending slow at the
  // last one.
  Flown p{GroundWorld({{0, 0, 0}}), {}};
  p.world.PlaceDrone(0, Eigen::Vector3d(0, 0, 10), 0.0, /*airborne=*/true);
  p.runner.emplace_back(config::FromString<Mission>(R"(
frame = "world"
[[steps]]
action = "path"
waypoints_m = [10.0, 0.0, 10.0, 10.0, 10.0, 10.0, 0.0, 10.0, 12.0]
speed_mps = 3.0
lookahead_m = 1.0
tolerance_m = 0.3
)"), &p.world, 0);
  const std::vector<Eigen::Vector3d> wps = {{10, 0, 10}, {10, 10, 10}, {0, 10, 12}};
  std::vector<double> closest(3, 1e9);
  double vmax = 0;
  for (int t = 0; t < 3000 && !p.runner[0].finished(); ++t) {
    p.runner[0].Update();
    p.world.Step(1);
    for (int k = 0; k < 3; ++k) {
      closest[k] = std::min(closest[k], (p.world.state(0).p_WB - wps[k]).norm());
    }
    vmax = std::max(vmax, p.world.state(0).v_WB.norm());
  }
  ASSERT_TRUE(p.runner[0].finished());
  EXPECT_TRUE(p.runner[0].outcomes()[0].succeeded) << p.runner[0].outcomes()[0].result;
  for (int k = 0; k < 3; ++k) EXPECT_LT(closest[k], 1.0) << "waypoint " << k;
  EXPECT_LT(closest[2], 0.3);
  EXPECT_GT(vmax, 2.5);
  EXPECT_LT(vmax, 3.6);
  EXPECT_LT(p.world.state(0).v_WB.norm(), 0.3);
  // A 30 m path at 3 m/s takes about 10 s plus the final approach, not much more.
  EXPECT_LT(p.runner[0].outcomes()[0].end_s, 16.0);
}

TEST(MissionRunner, CompletionConditionsMeanWhatTheySay) {
  // goto: within tolerance is not enough while still fast; it ends only when slow too.
  Flown g = FlyFromHover(R"(
[[steps]]
action = "goto"
target_m = [8.0, 0.0, 10.0]
speed_mps = 6.0
tolerance_m = 2.0
speed_tolerance_mps = 0.2
)", 1, 0);
  ASSERT_TRUE(g.runner[0].outcomes()[0].succeeded);
  EXPECT_LT(g.world.state(0).v_WB.norm(), 0.2);
  EXPECT_LT((g.world.state(0).p_WB - Eigen::Vector3d(8, 0, 10)).norm(), 2.0);
  // yaw: ends only when the turn rate is small as well.
  Flown y = FlyFromHover(R"(
[[steps]]
action = "yaw"
yaw_deg = 170.0
tolerance_deg = 20.0
yaw_rate_tolerance_dps = 2.0
)", 1, 0);
  ASSERT_TRUE(y.runner[0].outcomes()[0].succeeded);
  EXPECT_LT(std::abs(y.world.state(0).w_WB_B.z()), 2.0 * 3.14159265 / 180);
  // hover that loses altitude (a motors-off push first, then hover can't hold it in time):
  // reported as failed with result altitude_lost, not completed.
  Flown h = FlyFromHover(R"(
[[steps]]
action = "free"
duration_s = 0.6
[[steps]]
action = "hover"
duration_s = 3.0
tolerance_m = 0.3
[[steps]]
action = "altitude"
z_m = 8.0
[[steps]]
action = "hover"
duration_s = 1.0
tolerance_m = 0.2
)", 4, 0);
  ASSERT_TRUE(h.runner[0].finished());
  const auto& o = h.runner[0].outcomes();
  EXPECT_TRUE(o[0].succeeded);
  EXPECT_FALSE(o[1].succeeded);
  EXPECT_EQ(o[1].result, "altitude_lost");
  EXPECT_LT(o[1].end_s - o[1].start_s, 3.0);
  EXPECT_TRUE(o[2].succeeded);
  EXPECT_TRUE(o[3].succeeded) << "a settled hover holds its altitude";
  EXPECT_FALSE(h.runner[0].completed());
}

TEST(MissionRunner, AltitudeAndPathTargetsOutsideTheBoundsAreRefused) {
  MapConfig map;
  map.name = "empty";  // bounds z up to 80 m
  World w = GroundWorld({{0, 0, 0}}, BuildMap(map));
  Mission m = config::FromString<Mission>(R"(
frame = "world"
[[steps]]
action = "altitude"
z_m = 95.0
)");
  EXPECT_NE(testing::ErrorOf([&] { MissionRunner r(m, &w, 0); }).find("altitude target"),
            std::string::npos);
  m = config::FromString<Mission>(R"(
frame = "world"
[[steps]]
action = "path"
waypoints_m = [1.0, 0.0, 3.0, 500.0, 0.0, 3.0]
)");
  EXPECT_NE(testing::ErrorOf([&] { MissionRunner r(m, &w, 0); })
                .find("path waypoint (500, 0, 3) m"),
            std::string::npos);
}

}  // namespace counterswarm::world
