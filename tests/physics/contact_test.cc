#include "counterswarm/physics/contact.h"

#include <gtest/gtest.h>

#include "counterswarm/math/rotations.h"
#include "counterswarm/physics/airframe.h"
#include "counterswarm/physics/dynamics.h"

namespace counterswarm::physics {
namespace {

MotorCommand All(double u) { return MotorCommand{{u, u, u, u}}; }

// Steps for `seconds`, returning the most severe event seen.
ContactEvent Fly(const QuadrotorParams& p, const Scene& scene, const PhysicsParams& phys,
                 const MotorCommand& cmd, double seconds, QuadrotorState* s) {
  ContactEvent worst;
  const int n = static_cast<int>(std::lround(seconds / phys.substep_s));
  for (int i = 0; i < n; ++i) {
    ContactEvent e;
    StepQuadrotor(p, scene, phys, cmd, s, &e);
    MergeEvent(e, &worst);
  }
  return worst;
}

TEST(Contact, DroppedDroneComesToRestWithoutSinkingOrJitter) {
  const QuadrotorParams p = GenericQuad();
  Scene scene;
  scene.ground_z = 1.5;
  PhysicsParams phys;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 1.8), 0.4);
  s.q_WB = math::QuatFromEuler(0.1, -0.05, 0.4);
  s.motor = {0, 0, 0, 0};
  const ContactEvent e = Fly(p, scene, phys, All(0), 2.0, &s);
  EXPECT_EQ(e.kind, ContactEvent::Kind::kGroundTouch);
  EXPECT_GT(e.impact_speed_mps, 2.0);
  EXPECT_TRUE(s.landed);
  EXPECT_FALSE(s.crashed);
  const double rest_z = scene.ground_z + p.ground_clearance_m;
  EXPECT_DOUBLE_EQ(s.p_WB.z(), rest_z);
  EXPECT_NEAR(math::YawOf(s.q_WB), 0.4, 1e-9);  // levelled, heading kept
  // Resting: bit-identical position for another 5 s, zero velocity, no events.
  const Eigen::Vector3d rest = s.p_WB;
  for (int i = 0; i < 2500; ++i) {
    ContactEvent ev;
    StepQuadrotor(p, scene, phys, All(0.3), &s, &ev);  // idle throttle below the weight
    ASSERT_EQ(ev.kind, ContactEvent::Kind::kNone);
    ASSERT_EQ(s.p_WB, rest);
    ASSERT_EQ(s.v_WB, Eigen::Vector3d::Zero());
  }
}

TEST(Contact, HardDropIsACrashButStillRests) {
  const QuadrotorParams p = GenericQuad();
  Scene scene;
  PhysicsParams phys;
  phys.drag = false;  // so that the impact speed is sqrt(2 g h)
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 3.0), 0);
  s.motor = {0, 0, 0, 0};
  const ContactEvent e = Fly(p, scene, phys, All(0), 3.0, &s);
  EXPECT_EQ(e.kind, ContactEvent::Kind::kCrash);
  EXPECT_EQ(e.box_index, -1);
  EXPECT_NEAR(e.impact_speed_mps, std::sqrt(2 * 9.81 * (3.0 - p.ground_clearance_m)), 0.1);
  EXPECT_TRUE(s.crashed);
  EXPECT_TRUE(s.landed);
  EXPECT_DOUBLE_EQ(s.p_WB.z(), p.ground_clearance_m);
}

TEST(Contact, ThrustAboveWeightLiftsOff) {
  const QuadrotorParams p = GenericQuad();
  Scene scene;
  PhysicsParams phys;
  QuadrotorState s = RestingState(p, scene, 0, 0, 0);
  Fly(p, scene, phys, All(0.8), 1.0, &s);
  EXPECT_FALSE(s.landed);
  EXPECT_GT(s.p_WB.z(), 0.5);
}

TEST(Contact, FlyingIntoABoxStopsAtTheBoxAndReportsACrash) {
  const QuadrotorParams p = GenericQuad();
  Scene scene;
  Box b;
  b.min_W = Eigen::Vector3d(3, -2, 0);
  b.max_W = Eigen::Vector3d(4, 2, 6);
  scene.boxes = {Box{}, b};  // index 1; box 0 is degenerate at the origin below the ground
  scene.boxes[0].min_W = Eigen::Vector3d(-50, -50, -2);
  scene.boxes[0].max_W = Eigen::Vector3d(-49, -49, -1);
  PhysicsParams phys;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 2), 0);
  s.v_WB.x() = 6.0;
  ContactEvent crash;
  for (int i = 0; i < 1000 && crash.kind == ContactEvent::Kind::kNone; ++i) {
    StepQuadrotor(p, scene, phys, All(HoverSignal(p)), &s, &crash);
  }
  ASSERT_EQ(crash.kind, ContactEvent::Kind::kCrash);
  EXPECT_EQ(crash.box_index, 1);
  EXPECT_GT(crash.impact_speed_mps, 5.0);
  EXPECT_TRUE(s.crashed);
  EXPECT_NEAR(s.p_WB.x(), 3.0 - p.collision_radius_m, 1e-9);
  EXPECT_LE(s.v_WB.x(), 0.0);
  Fly(p, scene, phys, All(HoverSignal(p)), 1.0, &s);
  EXPECT_LE(s.p_WB.x(), 3.0 - p.collision_radius_m + 1e-9);  // never inside
}

TEST(Contact, GentleBoxTouchIsNotACrash) {
  const QuadrotorParams p = GenericQuad();
  Scene scene;
  scene.boxes.push_back(Box{Eigen::Vector3d(1, -2, 0), Eigen::Vector3d(2, 2, 6)});
  PhysicsParams phys;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(1 - p.collision_radius_m - 0.01, 0, 2), 0);
  s.v_WB.x() = 1.0;
  const ContactEvent e = Fly(p, scene, phys, All(HoverSignal(p)), 0.1, &s);
  EXPECT_EQ(e.kind, ContactEvent::Kind::kBoxTouch);
  EXPECT_EQ(e.box_index, 0);
  EXPECT_FALSE(s.crashed);
  EXPECT_LT(s.v_WB.x(), 0.0);  // bounced back with restitution
}

TEST(Contact, LandsOnABoxTop) {
  const QuadrotorParams p = GenericQuad();
  Scene scene;
  scene.boxes.push_back(Box{Eigen::Vector3d(-2, -2, 0), Eigen::Vector3d(2, 2, 1)});
  PhysicsParams phys;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 1.2), 0);
  s.motor = {0, 0, 0, 0};
  Fly(p, scene, phys, All(0), 2.0, &s);
  EXPECT_TRUE(s.landed);
  EXPECT_DOUBLE_EQ(s.p_WB.z(), 1.0 + p.ground_clearance_m);
  EXPECT_FALSE(OverlapsBox(p, s.p_WB, scene.boxes[0]));
}

TEST(Contact, LeavingWorldBoundsIsReportedAndClamped) {
  const QuadrotorParams p = GenericQuad();
  Scene scene;
  scene.bounds_min_W = Eigen::Vector3d(-10, -10, -1);
  scene.bounds_max_W = Eigen::Vector3d(10, 10, 20);
  PhysicsParams phys;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(9.9, 0, 5), 0);
  s.v_WB.x() = 5;
  const ContactEvent e = Fly(p, scene, phys, All(HoverSignal(p)), 0.2, &s);
  EXPECT_EQ(e.kind, ContactEvent::Kind::kOutOfBounds);
  EXPECT_TRUE(s.crashed);
  EXPECT_LE(s.p_WB.x(), 10.0);
}

// Sliding on the ground under Coulomb friction (contact.h): every substep gravity presses
// the vehicle into the ground, the contact removes that normal velocity g·h and the
// tangential speed loses μ·g·h with it. So the body decelerates at exactly μ·g (0.6 · 9.81
// = 5.886 m/s²) until its speed drops below rest_speed_mps; there it settles (landed,
// velocity zeroed) and stays put. Drag is off so that friction alone slows it down.
TEST(Contact, FrictionDeceleratesAtMuGAndStops) {
  const QuadrotorParams p = GenericQuad();
  Scene scene;
  PhysicsParams phys;
  phys.drag = false;
  const double rest_z = scene.ground_z + p.ground_clearance_m;
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, rest_z), 0);  // touching the ground
  s.motor = {0, 0, 0, 0};
  const double v0 = 2.0;
  s.v_WB = Eigen::Vector3d(v0, 0, 0);
  const double mu_g = scene.material.friction * p.gravity;
  ASSERT_GT(mu_g, 5.0);

  // 0.1 s of sliding: v = v0 − μ g t, x ≈ v0 t − ½ μ g t².
  Fly(p, scene, phys, All(0), 0.1, &s);
  EXPECT_FALSE(s.landed);
  EXPECT_NEAR(s.v_WB.x(), v0 - mu_g * 0.1, 1e-6);
  EXPECT_NEAR(s.v_WB.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.v_WB.z(), 0.0, 1e-12);
  EXPECT_NEAR(s.p_WB.x(), v0 * 0.1 - 0.5 * mu_g * 0.01, 1e-3);
  EXPECT_NEAR(s.p_WB.z(), rest_z, 1e-6);

  // It comes to rest when the speed falls below rest_speed_mps: at t = (v0 − v_rest) / μg,
  // after sliding (v0² − v_rest²) / 2μg.
  const double v_rest = phys.rest_speed_mps;
  double t = 0.1;
  while (!s.landed && t < 1.0) {
    Fly(p, scene, phys, All(0), phys.substep_s, &s);
    t += phys.substep_s;
  }
  ASSERT_TRUE(s.landed) << "still sliding at " << s.v_WB.x() << " m/s after " << t << " s";
  EXPECT_NEAR(t, (v0 - v_rest) / mu_g, 2 * phys.substep_s);
  EXPECT_NEAR(s.p_WB.x(), (v0 * v0 - v_rest * v_rest) / (2 * mu_g), 5e-3);
  EXPECT_EQ(s.v_WB, Eigen::Vector3d::Zero());
  EXPECT_FALSE(s.crashed);

  // At rest it stays exactly where it stopped.
  const Eigen::Vector3d stopped = s.p_WB;
  Fly(p, scene, phys, All(0), 2.0, &s);
  EXPECT_TRUE(s.landed);
  EXPECT_EQ(s.p_WB, stopped);
  EXPECT_EQ(s.v_WB, Eigen::Vector3d::Zero());
}

// The contact box rotates with the drone: rolled 30°, its lowest rotor tip reaches
// R sin 30° + c cos 30° below the CG, so it touches the ground from higher than a level one.
TEST(Contact, OrientedBoxTouchesTheGroundWithItsLowestCorner) {
  const QuadrotorParams p = GenericQuad();
  Scene scene;
  PhysicsParams phys;
  const double roll = M_PI / 6;
  const double reach = p.collision_radius_m * std::sin(roll) + p.ground_clearance_m * std::cos(roll);
  QuadrotorState s = HoveringState(p, Eigen::Vector3d(0, 0, 0.5 * (reach + p.ground_clearance_m)), 0);
  s.q_WB = math::QuatFromEuler(roll, 0, 0);
  s.motor = {0, 0, 0, 0};
  s.v_WB.z() = -1.0;
  ContactEvent e;
  StepQuadrotor(p, scene, phys, All(0), &s, &e);
  EXPECT_EQ(e.kind, ContactEvent::Kind::kGroundTouch);
  EXPECT_NEAR(s.p_WB.z(), reach, 1e-9);  // pushed out to the corner's reach, not to c
  EXPECT_GT(s.v_WB.z(), 0.0);            // bounced
  // Level, at the same height, it is airborne and falls freely.
  QuadrotorState level = HoveringState(p, Eigen::Vector3d(0, 0, 0.5 * (reach + p.ground_clearance_m)), 0);
  level.motor = {0, 0, 0, 0};
  StepQuadrotor(p, scene, phys, All(0), &level, &e);
  EXPECT_EQ(e.kind, ContactEvent::Kind::kNone);
}

// Against a wall, a steeply pitched drone is thinner along x than the level one.
TEST(Contact, OrientedBoxOverlapFollowsTheAttitude) {
  const QuadrotorParams p = GenericQuad();
  const Box wall{Eigen::Vector3d(1, -5, 0), Eigen::Vector3d(2, 5, 10)};
  const Eigen::Vector3d at(1 - 0.8 * p.collision_radius_m, 0, 3);
  EXPECT_TRUE(OverlapsBox(p, at, wall));
  const Eigen::Quaterniond pitched = math::QuatFromEuler(0, 1.2, 0);
  EXPECT_FALSE(OverlapsBox(p, at, wall, pitched));  // x reach R cos 1.2 + c sin 1.2 < 0.8 R
  const Eigen::Quaterniond yawed = math::QuatFromYaw(M_PI / 4);  // square footprint corner first
  EXPECT_TRUE(OverlapsBox(p, Eigen::Vector3d(1 - 1.2 * p.collision_radius_m, 0, 3), wall, yawed));
  EXPECT_FALSE(OverlapsBox(p, Eigen::Vector3d(1 - 1.2 * p.collision_radius_m, 0, 3), wall));
}

// AirSim's contact preset (ContactMaterial::AirSim(): restitution 0.55, friction 0.5, ground
// lock): landing straight on at 2 m/s (above rest_speed_mps, below crash_speed_mps) rests at
// once; without the lock the same touchdown bounces with restitution 0.55; a landing that
// slides faster than it descends is not "straight on" and bounces too.
TEST(Contact, AirSimGroundLockRestsAStraightLanding) {
  const QuadrotorParams p = GenericQuad();
  PhysicsParams phys;
  phys.drag = false;
  auto touchdown = [&](const ContactMaterial& m, const Eigen::Vector3d& v, QuadrotorState* s) {
    Scene scene;
    scene.material = m;
    *s = HoveringState(p, Eigen::Vector3d(0, 0, p.ground_clearance_m + 0.001), 0.3);
    s->q_WB = math::QuatFromEuler(0.1, 0.05, 0.3);
    s->motor = {0, 0, 0, 0};
    s->v_WB = v;
    ContactEvent e;
    for (int i = 0; i < 5 && e.kind == ContactEvent::Kind::kNone; ++i) StepQuadrotor(p, scene, phys, All(0), s, &e);
    return e;
  };
  const ContactMaterial airsim = ContactMaterial::AirSim();
  EXPECT_DOUBLE_EQ(airsim.restitution, 0.55);
  EXPECT_DOUBLE_EQ(airsim.friction, 0.5);
  EXPECT_TRUE(airsim.ground_lock);
  QuadrotorState s;
  ContactEvent e = touchdown(airsim, Eigen::Vector3d(0.5, 0, -2), &s);
  EXPECT_EQ(e.kind, ContactEvent::Kind::kGroundTouch);
  EXPECT_TRUE(s.landed);
  EXPECT_EQ(s.v_WB, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(s.p_WB.z(), p.ground_clearance_m);
  EXPECT_NEAR(math::YawOf(s.q_WB), 0.3, 1e-9);
  EXPECT_NEAR(math::EulerFromQuat(s.q_WB).x(), 0.0, 1e-12);

  ContactMaterial no_lock = airsim;
  no_lock.ground_lock = false;
  e = touchdown(no_lock, Eigen::Vector3d(0.5, 0, -2), &s);
  EXPECT_FALSE(s.landed);
  EXPECT_NEAR(s.v_WB.z(), 0.55 * e.impact_speed_mps, 1e-9);

  e = touchdown(airsim, Eigen::Vector3d(2.5, 0, -2), &s);  // sliding faster than descending
  EXPECT_FALSE(s.landed);
  EXPECT_GT(s.v_WB.z(), 1.0);
}

}  // namespace
}  // namespace counterswarm::physics
