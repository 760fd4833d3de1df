#include "counterswarm/world/world.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/rng.h"
#include "counterswarm/physics/airframe.h"
#include "counterswarm/world/maps.h"

namespace counterswarm::world {
namespace {

physics::Scene EmptyScene() {
  MapConfig c;
  c.name = "empty";
  return BuildMap(c);
}

World HoverWorld(physics::Scene scene, std::vector<Eigen::Vector3d> positions,
                 ThreadPool* pool = nullptr, uint64_t seed = 1) {
  World w(std::move(scene), physics::PhysicsParams{}, seed, pool);
  for (const auto& p : positions) {
    w.AddDrone(physics::GenericQuad(), control::CascadeParams{},
               physics::HoveringState(physics::GenericQuad(), p, 0.0));
  }
  return w;
}

int CountEvents(const std::vector<WorldEvent>& ev, WorldEvent::Kind kind, int drone = -1) {
  int n = 0;
  for (const auto& e : ev) n += e.kind == kind && (drone < 0 || e.drone == drone);
  return n;
}

TEST(World, FromDefaultSettingsHasOneDroneOnTheGroundOfTheBlocksMap) {
  WorldSettings s;
  World w(s);
  ASSERT_EQ(w.num_drones(), 1);
  EXPECT_EQ(w.scene().boxes.size(), static_cast<size_t>(s.map.num_blocks));
  const DroneSensors d = w.Sense(0);
  EXPECT_TRUE(d.landed);
  EXPECT_FALSE(d.crashed);
  EXPECT_NEAR(d.p_WB.x(), 0.0, 1e-12);
  EXPECT_EQ(w.name(0), "drone0");
  EXPECT_DOUBLE_EQ(w.tick_s(), 0.02);
}

TEST(World, SensingReportsStateEulerAndRotorSpeeds) {
  World w = HoverWorld(EmptyScene(), {{1, 2, 5}});
  const double yaw = 0.7;
  w.PlaceDrone(0, {1, 2, 5}, yaw, /*airborne=*/true);
  w.Hover(0);
  w.Step(50);
  const DroneSensors s = w.Sense(0);
  EXPECT_NEAR(s.p_WB.z(), 5.0, 0.05);
  EXPECT_NEAR(s.euler_rpy.z(), yaw, 0.02);
  EXPECT_NEAR(s.euler_rpy.x(), 0.0, 0.02);
  EXPECT_TRUE(s.q_WB.isApprox(w.state(0).q_WB));
  EXPECT_EQ(s.w_WB_B, w.state(0).w_WB_B);
  EXPECT_FALSE(s.landed);
  EXPECT_NEAR(s.time_s, 1.0, 1e-9);
  // Hovering: rotor speed = max_rpm * sqrt(hover signal) for the linear thrust model.
  const auto& a = w.airframe(0);
  const double hover = physics::HoverSignal(a);
  for (int r = 0; r < 4; ++r) {
    EXPECT_NEAR(s.rotor_rpm[r], a.rotors[r].max_rpm * std::sqrt(hover), 0.05 * a.rotors[r].max_rpm);
    EXPECT_DOUBLE_EQ(s.motor[r], w.state(0).motor[r]);
  }
}

TEST(World, VelocityAndMoveToCommandsMoveTheDrone) {
  World w = HoverWorld(EmptyScene(), {{0, 0, 3}, {0, 10, 3}});
  w.SetVelocityHeadless(0, {2, 0, 0}, 0.0);
  w.MoveTo(1, {5, 10, 4}, 3.0);
  w.Step(1000);  // 20 s (the position loop is AirSim's gentle P 0.25 /s)
  EXPECT_GT(w.state(0).p_WB.x(), 35.0);
  EXPECT_NEAR(w.state(0).v_WB.x(), 2.0, 0.2);
  EXPECT_NEAR((w.state(1).p_WB - Eigen::Vector3d(5, 10, 4)).norm(), 0.0, 0.3);
  EXPECT_TRUE(w.events().empty());
}

TEST(World, BadCommandsThrowAndKeepThePreviousCommand) {
  World w = HoverWorld(EmptyScene(), {{0, 0, 3}});
  w.MoveTo(0, {1, 1, 3}, 2.0);
  EXPECT_THROW(w.SetMotors(0, NAN, 0, 0, 0), Error);
  EXPECT_THROW(w.SetMotors(0, 1.5, 0, 0, 0), Error);
  EXPECT_THROW(w.Hover(3), Error);
  EXPECT_EQ(w.command(0).mode, control::Mode::kPosition);
}

TEST(World, DroneCommandedIntoABoxReportsACrash) {
  physics::Scene scene = EmptyScene();
  physics::Box box;
  box.min_W = {8, -5, 0};
  box.max_W = {10, 5, 10};
  scene.boxes.push_back(box);
  World w = HoverWorld(scene, {{0, 0, 3}});
  w.SetVelocityHeadless(0, {6, 0, 0}, 0.0);
  std::vector<WorldEvent> crashes;
  for (int t = 0; t < 250 && crashes.empty(); ++t) {
    w.Step(1);
    for (const auto& e : w.events()) {
      if (e.kind == WorldEvent::Kind::kCrash) crashes.push_back(e);
    }
  }
  ASSERT_FALSE(crashes.empty()) << "no crash reported; x = " << w.state(0).p_WB.x();
  EXPECT_EQ(crashes[0].drone, 0);
  EXPECT_EQ(crashes[0].box_index, 0);
  EXPECT_EQ(crashes[0].other_drone, -1);
  EXPECT_GT(crashes[0].impact_speed_mps, w.physics().crash_speed_mps);
  EXPECT_TRUE(w.Sense(0).crashed);
  EXPECT_LT(w.state(0).p_WB.x(), 8.0) << "the drone must stop at the box";
  const CollisionInfo c = w.Sense(0).collision;
  EXPECT_TRUE(c.has_collided);
  EXPECT_EQ(c.box_index, 0);
  EXPECT_GE(c.tick, crashes[0].tick);
  w.PlaceDrone(0, {0, 0, 3}, 0.0, true);
  EXPECT_FALSE(w.Sense(0).collision.has_collided);
  EXPECT_FALSE(w.Sense(0).crashed);
}

// A box touch below the crash speed is no crash, but it is recorded: one contact event per
// contact onset, so a drone pinned against a box for 30 s leaves one (issue 10 section 4).
TEST(World, GentleBoxTouchIsAContactEventOncePerOnset) {
  physics::Scene scene = EmptyScene();
  physics::Box box;
  box.min_W = {8, -5, 0};
  box.max_W = {10, 5, 10};
  scene.boxes.push_back(box);
  World w = HoverWorld(scene, {{6, 0, 3}});
  w.SetVelocityHeadless(0, {1.0, 0, 0}, 0.0);  // into the box at 1 m/s, and keep pushing
  int contacts = 0, crashes = 0;
  WorldEvent first;
  for (int t = 0; t < 1500; ++t) {  // 30 s
    w.Step(1);
    for (const auto& e : w.events()) {
      if (e.kind == WorldEvent::Kind::kContact && contacts++ == 0) first = e;
      crashes += e.kind == WorldEvent::Kind::kCrash;
    }
  }
  EXPECT_EQ(crashes, 0);
  ASSERT_GE(contacts, 1) << "no contact reported; x = " << w.state(0).p_WB.x();
  EXPECT_LE(contacts, 3) << "once per contact onset, not once per tick";
  EXPECT_EQ(first.drone, 0);
  EXPECT_EQ(first.box_index, 0);
  EXPECT_EQ(first.other_drone, -1);
  EXPECT_LT(first.impact_speed_mps, w.physics().crash_speed_mps);
  EXPECT_FALSE(w.Sense(0).crashed);
  EXPECT_GT(w.state(0).p_WB.x(), 7.0) << "pinned against the box";
  EXPECT_STREQ(EventKindName(WorldEvent::Kind::kContact), "contact");
}

TEST(World, SetDroneStateTeleportsIntoAGivenStateAndClearsTheCrash) {
  World w = HoverWorld(EmptyScene(), {{0, 0, 3}});
  w.SetMotors(0, 0, 0, 0, 0);
  w.Step(100);  // falls and crashes
  ASSERT_TRUE(w.Sense(0).crashed);
  physics::QuadrotorState s = physics::HoveringState(w.airframe(0), {1, 2, 4}, 0.0);
  s.v_WB = {0.5, -0.25, 0.1};
  s.w_WB_B = {0.1, -0.2, 0.3};
  s.q_WB = Eigen::Quaterniond(2, 0, 0, 0.2);  // not unit: renormalised
  s.crashed = true;  // cleared
  s.time_s = 123.0;  // ignored: the drone keeps its clock
  const double t = w.state(0).time_s;
  w.SetDroneState(0, s);
  const physics::QuadrotorState& x = w.state(0);
  EXPECT_EQ(x.p_WB, s.p_WB);
  EXPECT_EQ(x.v_WB, s.v_WB);
  EXPECT_EQ(x.w_WB_B, s.w_WB_B);
  EXPECT_NEAR(x.q_WB.norm(), 1.0, 1e-15);
  EXPECT_TRUE(x.q_WB.isApprox(Eigen::Quaterniond(2, 0, 0, 0.2).normalized()));
  EXPECT_FALSE(x.crashed);
  EXPECT_FALSE(w.Sense(0).collision.has_collided);
  EXPECT_EQ(x.time_s, t);
  EXPECT_EQ(w.command(0).mode, control::Mode::kHover);
  // The velocity is real: one open-loop tick at the hover signal moves along it.
  w.SetMotors(0, s.motor[0], s.motor[1], s.motor[2], s.motor[3]);
  w.Step(1);
  EXPECT_NEAR(w.state(0).p_WB.x(), 1.0 + 0.5 * w.tick_s(), 1e-3);
  EXPECT_NEAR(w.state(0).p_WB.y(), 2.0 - 0.25 * w.tick_s(), 1e-3);
  // Bad states are refused and leave the drone alone.
  physics::QuadrotorState bad = s;
  bad.v_WB.x() = NAN;
  EXPECT_THROW(w.SetDroneState(0, bad), Error);
  bad = s;
  bad.motor[2] = 1.5;
  EXPECT_THROW(w.SetDroneState(0, bad), Error);
  bad = s;
  bad.q_WB = Eigen::Quaterniond(0, 0, 0, 0);
  EXPECT_THROW(w.SetDroneState(0, bad), Error);
  EXPECT_THROW(w.SetDroneState(5, s), Error);
  EXPECT_NEAR(w.state(0).p_WB.x(), 1.0 + 0.5 * w.tick_s(), 1e-3);
}

TEST(World, DronesFlyingIntoEachOtherReportCrashesOnce) {
  World w = HoverWorld(EmptyScene(), {{0, 0, 3}, {4, 0, 3}, {0, 20, 3}});
  w.MoveTo(0, {4, 0, 3}, 2.0);
  w.MoveTo(1, {0, 0, 3}, 2.0);
  std::vector<WorldEvent> all;
  for (int t = 0; t < 200; ++t) {
    w.Step(1);
    all.insert(all.end(), w.events().begin(), w.events().end());
  }
  int c0 = 0, c1 = 0;
  for (const auto& e : all) {
    if (e.kind != WorldEvent::Kind::kCrash || e.other_drone < 0) continue;
    if (e.drone == 0) {
      ++c0;
      EXPECT_EQ(e.other_drone, 1);
    }
    if (e.drone == 1) {
      ++c1;
      EXPECT_EQ(e.other_drone, 0);
    }
    EXPECT_NE(e.drone, 2);
  }
  EXPECT_GE(c0, 1);
  EXPECT_GE(c1, 1);
  EXPECT_LE(c0, 3) << "one event per contact onset, not one per tick";
  EXPECT_TRUE(w.Sense(0).crashed);
  EXPECT_FALSE(w.Sense(2).crashed);
  EXPECT_EQ(w.Sense(0).collision.other_drone, 1);
  EXPECT_FALSE(w.Sense(2).collision.has_collided);
  // Switched off, no drone-drone events.
  World quiet = HoverWorld(EmptyScene(), {{0, 0, 3}, {0.2, 0, 3}});
  quiet.set_drone_collisions(false);
  quiet.Step(5);
  EXPECT_EQ(CountEvents(quiet.events(), WorldEvent::Kind::kCrash), 0);
}

// The grid-based overlap check reports, for every drone, exactly the lowest-id drone whose
// collision sphere it overlaps (3-D distance), as the all-pairs check would.
TEST(World, DroneOverlapsInADenseSwarmMatchAllPairs) {
  Rng rng(11);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 300; ++i) {
    p.emplace_back(rng.Uniform(-6, 6), rng.Uniform(-6, 6), rng.Uniform(2.0, 2.6));
  }
  World w = HoverWorld(EmptyScene(), p);
  w.Step(1);
  std::vector<int> expect(p.size(), -1);
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t j = 0; j < p.size(); ++j) {
      if (j == i) continue;
      const double r = 2 * physics::GenericQuad().collision_radius_m;
      if ((w.state(i).p_WB - w.state(j).p_WB).squaredNorm() < r * r) {
        expect[i] = static_cast<int>(j);
        break;
      }
    }
  }
  std::vector<int> got(p.size(), -1);
  for (const auto& e : w.events()) {
    if (e.kind == WorldEvent::Kind::kCrash && e.other_drone >= 0) got[e.drone] = e.other_drone;
  }
  EXPECT_EQ(got, expect);
  EXPECT_GT(std::count_if(expect.begin(), expect.end(), [](int j) { return j >= 0; }), 10)
      << "the swarm is dense enough to overlap";
}

TEST(World, TakeoffThenLandReportsLanded) {
  World w(EmptyScene(), physics::PhysicsParams{}, 1);
  w.AddDrone(physics::GenericQuad(), control::CascadeParams{}, physics::QuadrotorState{});
  w.PlaceDrone(0, {2, 3, 0}, 0.0, /*airborne=*/false);
  ASSERT_TRUE(w.state(0).landed);
  w.set_takeoff_height(0, 2.0);
  w.Takeoff(0);
  w.Step(1000);
  EXPECT_FALSE(w.state(0).landed);
  EXPECT_NEAR(w.state(0).p_WB.z(), 2.0, 0.3);
  w.Land(0);
  int landed = 0;
  for (int t = 0; t < 1000; ++t) {
    w.Step(1);
    landed += CountEvents(w.events(), WorldEvent::Kind::kLanded, 0);
    EXPECT_EQ(CountEvents(w.events(), WorldEvent::Kind::kCrash), 0);
  }
  EXPECT_EQ(landed, 1);
  EXPECT_TRUE(w.state(0).landed);
  EXPECT_FALSE(w.state(0).crashed);
  EXPECT_NEAR(w.state(0).p_WB.x(), 2.0, 0.3);
}

TEST(World, LeavingTheBoundsIsAnEvent) {
  physics::Scene scene = EmptyScene();
  scene.bounds_max_W.z() = 5.0;
  World w = HoverWorld(scene, {{0, 0, 3}});
  w.SetVelocityHeadless(0, {0, 0, 3}, 0.0);
  int oob = 0;
  for (int t = 0; t < 200; ++t) {
    w.Step(1);
    oob += CountEvents(w.events(), WorldEvent::Kind::kOutOfBounds, 0);
  }
  EXPECT_GE(oob, 1);
  EXPECT_TRUE(w.Sense(0).crashed);
}

TEST(World, SpawnInRegionsStaysInsideAndApart) {
  physics::Scene scene = EmptyScene();
  physics::Box box;  // fills part of region 0: no drone may spawn inside it
  box.min_W = {-5, -5, 0};
  box.max_W = {0, 0, 20};
  scene.boxes.push_back(box);
  World w = HoverWorld(scene, std::vector<Eigen::Vector3d>(12, Eigen::Vector3d(0, 0, 50)));
  std::vector<SpawnRegion> regions(2);
  regions[0].min_W = {-5, -5, 2};
  regions[0].max_W = {5, 5, 6};
  regions[1].min_W = {20, 20, 0};  // on the ground
  regions[1].max_W = {30, 25, 0};
  regions[1].yaw_min_rad = 0.5;
  regions[1].yaw_max_rad = 1.0;
  w.SpawnInRegions(regions, 1.5);
  for (int i = 0; i < w.num_drones(); ++i) {
    const SpawnRegion& r = regions[i % 2];
    const auto& x = w.state(i);
    for (int a = 0; a < 2; ++a) {
      EXPECT_GE(x.p_WB[a], r.min_W[a]);
      EXPECT_LE(x.p_WB[a], r.max_W[a]);
    }
    EXPECT_FALSE(x.p_WB.x() < 0 && x.p_WB.y() < 0 && i % 2 == 0) << "inside the box";
    if (i % 2 == 0) {
      EXPECT_GE(x.p_WB.z(), 2.0);
      EXPECT_FALSE(x.landed);
    } else {
      EXPECT_TRUE(x.landed);
      const double yaw = w.Sense(i).euler_rpy.z();
      EXPECT_GE(yaw, 0.5 - 1e-9);
      EXPECT_LE(yaw, 1.0 + 1e-9);
    }
    for (int j = 0; j < i; ++j) EXPECT_GE((x.p_WB - w.state(j).p_WB).norm(), 1.5 - 0.1);
  }
  // Deterministic per seed.
  World w2 = HoverWorld(scene, std::vector<Eigen::Vector3d>(12, Eigen::Vector3d(0, 0, 50)));
  w2.SpawnInRegions(regions, 1.5);
  EXPECT_EQ(w.StateHash(), w2.StateHash());
  // A region too small for the drones is an error, not a hang.
  std::vector<SpawnRegion> tiny(1);
  tiny[0].min_W = {10, 10, 3};
  tiny[0].max_W = {10.1, 10.1, 3};
  EXPECT_THROW(w.SpawnInRegions(tiny, 1.0), Error);
}

// Drives every drone with a seeded sequence of mixed commands.
void ScriptedFlight(World* w, int ticks, uint64_t seed) {
  Rng cmd_rng(seed, 99);
  for (int t = 0; t < ticks; t += 250) {
    for (int i = 0; i < w->num_drones(); ++i) {
      switch ((t / 250 + i) % 4) {
        case 0:
          w->SetVelocityHeadless(i, {cmd_rng.Uniform(-3, 3), cmd_rng.Uniform(-3, 3), cmd_rng.Uniform(-0.5, 0.5)},
                                 cmd_rng.Uniform(-3, 3));
          break;
        case 1: w->MoveTo(i, {cmd_rng.Uniform(-8, 8), cmd_rng.Uniform(-8, 8), cmd_rng.Uniform(2, 6)}, 4.0); break;
        case 2: w->SetVelocityYawRate(i, {cmd_rng.Uniform(-2, 2), 0, 0}, cmd_rng.Uniform(-1, 1)); break;
        default: w->RotateToYaw(i, cmd_rng.Uniform(-3, 3)); break;
      }
    }
    w->Step(std::min(250, ticks - t));
  }
}

uint64_t RunForHash(int threads, uint64_t seed, int ticks) {
  ThreadPool pool(threads);
  WorldSettings s;
  s.seed = seed;
  s.map.name = "empty";
  s.vehicles.assign(6, VehicleSettings{});
  World w(s, &pool);
  std::vector<SpawnRegion> region(1);
  region[0].min_W = {-6, -6, 2};
  region[0].max_W = {6, 6, 5};
  w.SpawnInRegions(region, 2.0);
  ScriptedFlight(&w, ticks, seed);
  return w.StateHash();
}

TEST(World, DeterministicFor1And2ThreadsOver10000Ticks) {
  const uint64_t one = RunForHash(1, 7, 10000);
  const uint64_t two = RunForHash(2, 7, 10000);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, RunForHash(1, 7, 10000));
  EXPECT_NE(one, RunForHash(2, 8, 10000)) << "another seed must give another trajectory";
}

TEST(World, SnapshotRestoreReproducesTheTrajectory) {
  ThreadPool pool(2);
  World w = HoverWorld(EmptyScene(), {{0, 0, 3}, {5, 0, 3}, {0, 5, 3}}, &pool);
  ScriptedFlight(&w, 300, 3);
  const WorldSnapshot snap = w.Snapshot();
  const uint64_t at_snap = w.StateHash();
  ScriptedFlight(&w, 1000, 4);
  const uint64_t after = w.StateHash();
  const Eigen::Vector3d p_after = w.state(2).p_WB;
  w.AddDrone(physics::GenericQuad(), control::CascadeParams{},
             physics::HoveringState(physics::GenericQuad(), {9, 9, 9}, 0));  // restored away
  w.Restore(snap);
  EXPECT_EQ(w.num_drones(), 3);
  EXPECT_EQ(w.StateHash(), at_snap);
  EXPECT_EQ(w.tick(), 300);
  ScriptedFlight(&w, 1000, 4);
  EXPECT_EQ(w.StateHash(), after);
  EXPECT_EQ(w.state(2).p_WB, p_after);
}

TEST(World, CameraSeesOtherDronesButNotItself) {
  World w = HoverWorld(EmptyScene(), {{0, 0, 3}, {4, 0, 3}});
  CameraConfig cam;
  cam.width = 33;
  cam.height = 25;
  cam.offset_m = {0, 0, 0};
  CameraImage img;
  w.RenderCamera(0, cam, &img);
  EXPECT_EQ(img.seg(16, 12), SegDroneId(1));
  EXPECT_NEAR(img.depth(16, 12), 4.0 - w.airframe(1).collision_radius_m, 0.02);
  w.RenderCamera(1, cam, &img);  // drone 1 looks along +x, away from drone 0
  for (uint16_t id : img.segmentation) EXPECT_LT(id, kSegDroneBase);
}

}  // namespace
}  // namespace counterswarm::world
