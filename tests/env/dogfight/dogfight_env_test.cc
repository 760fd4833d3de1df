// The dogfight arena (issue 11): cone geometry at its edges (both axis options), health
// drain and reset, every termination case 1–7 from scripted states with its victor and
// rewards, the tie order, the shaping reward in the env, the generation table in the env,
// action clamping and sanitising, the observation layout (world and egocentric), spawns and
// their alternation, determinism and allocation-free stepping. The properties every env
// shares (bounds, thread-count determinism, auto-reset) are in
// tests/env/core/conformance_test.cc.
#include "counterswarm/env/dogfight/dogfight_env.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/env/core/batch_buffers.h"
#include "counterswarm/env/core/batched_env.h"
#include "counterswarm/math/rotations.h"
#include "counterswarm/physics/airframe.h"
#include "support/allocation_counter.h"
#include "support/error_of.h"


namespace counterswarm::env::dogfight {
namespace {

using counterswarm::testing::ErrorOf;

constexpr double kPi = std::numbers::pi;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// One env's observation, owned.
struct Obs {
  explicit Obs(const EnvSpec& spec) {
    for (const auto& f : spec.obs)
      data.emplace_back(static_cast<size_t>(f.size() * spec.agents_per_env), NAN);
    view.num_fields = static_cast<int>(data.size());
    for (size_t f = 0; f < data.size(); ++f) view.field[f] = data[f];
  }
  float at(int field, int agent, int k) const { return data[field][agent * kDroneObsDim + k]; }
  std::vector<std::vector<float>> data;
  ObsView view;
};

// A drone hovering at p with heading yaw, moving at v (the set-points start there too).
physics::QuadrotorState Drone(const Eigen::Vector3d& p, double yaw,
                              const Eigen::Vector3d& v = Eigen::Vector3d::Zero()) {
  physics::QuadrotorState s = physics::HoveringState(physics::GenericQuad(), p, yaw);
  s.v_WB = v;
  return s;
}

// Both agents' zero actions (keep the set-points).
std::vector<float> Zero() { return std::vector<float>(kNumAgents * kDogfightActionDim, 0.f); }

// Steps with zero actions until the episode ends (at most `limit` ticks); returns the last
// outcome.
StepOutcome RunToEnd(DogfightEnv& env, int limit = 2000) {
  StepOutcome o;
  for (int t = 0; t < limit && !env.done(); ++t) o = env.Step(Zero());
  return o;
}

// A config without the shaping reward (rewards are then exactly the terminal ones).
DogfightConfig Unshaped() {
  DogfightConfig c;
  c.shaping.last_generation = 0;
  return c;
}

// ----------------------------------------------------------------------- cone geometry

TEST(Cone, EdgesApexRimBehindAndBeyond) {
  const Eigen::Vector3d apex(1, 2, 3), x = Eigen::Vector3d::UnitX();
  auto in = [&](double a, double b, double c) {
    return InsideCone(apex, x, apex + Eigen::Vector3d(a, b, c), 15.0, 4.0);
  };
  EXPECT_TRUE(in(0, 0, 0));        // the apex
  EXPECT_TRUE(in(0.01, 0, 0));     // just in front of it
  EXPECT_FALSE(in(-0.01, 0, 0));   // just behind it
  EXPECT_FALSE(in(-5, 0, 0));      // behind
  EXPECT_FALSE(in(0, 0.01, 0));    // beside the apex (radius 0 there)
  EXPECT_TRUE(in(7.5, 0, 0));      // on the axis
  EXPECT_TRUE(in(15, 0, 0));       // the far end's centre
  EXPECT_FALSE(in(15.01, 0, 0));   // just beyond the length
  EXPECT_TRUE(in(15, 3.99, 0));    // inside the far rim
  EXPECT_TRUE(in(15, 0, -3.99));
  EXPECT_FALSE(in(15, 4.01, 0));   // outside the far rim
  EXPECT_FALSE(in(15.01, 3.9, 0));  // rim radius but beyond the length
  // Half way the radius is 2 m, in any direction around the axis.
  EXPECT_TRUE(in(7.5, 1.99, 0));
  EXPECT_FALSE(in(7.5, 2.01, 0));
  EXPECT_TRUE(in(7.5, 1.40, 1.40));  // 1.98 m off axis
  EXPECT_FALSE(in(7.5, 1.42, 1.42));  // 2.008 m off axis
  EXPECT_FALSE(InsideCone(apex, x, Eigen::Vector3d(NAN, 0, 0), 15, 4));
  // Another axis and size.
  const Eigen::Vector3d diag = Eigen::Vector3d(1, 1, 0).normalized();
  EXPECT_TRUE(InsideCone(Eigen::Vector3d::Zero(), diag, 10 * diag, 10, 1));
  EXPECT_FALSE(InsideCone(Eigen::Vector3d::Zero(), diag, Eigen::Vector3d(10, 0, 0), 10, 1));
}

TEST(Cone, HeadingAxisIgnoresTiltBodyAxisFollowsIt) {
  // Yaw 90° (facing +y), pitched 0.3 rad nose down (positive pitch about body y tips the
  // nose toward -z).
  const Eigen::Quaterniond q = math::QuatFromEuler(0.0, 0.3, kPi / 2);
  const Eigen::Vector3d heading = ConeAxisOf(ConeAxis::kHeading, q);
  const Eigen::Vector3d body = ConeAxisOf(ConeAxis::kBody, q);
  EXPECT_NEAR(heading.x(), 0.0, 1e-12);
  EXPECT_NEAR(heading.y(), 1.0, 1e-12);
  EXPECT_NEAR(heading.z(), 0.0, 1e-12);
  EXPECT_NEAR(body.y(), std::cos(0.3), 1e-9);
  EXPECT_NEAR(body.z(), -std::sin(0.3), 1e-9);
  EXPECT_NEAR(body.norm(), 1.0, 1e-12);
  // A target 3 m below the heading line, 10 m ahead: outside the heading cone (radius 2.67
  // m there), on the body axis.
  const Eigen::Vector3d p(0, 0, 40), target = p + 10.44 * body;
  EXPECT_FALSE(InsideCone(p, heading, target, 15, 4));
  EXPECT_TRUE(InsideCone(p, body, target, 15, 4));
}

// The same geometry through the env: the trainer 10 m ahead and 3.2 m below a trainee
// pitched nose down is locked with cone_axis = body only.
TEST(DogfightEnv, ConeAxisOptionDecidesTheLock) {
  for (const char* axis : {"heading", "body"}) {
    DogfightConfig c = Unshaped();
    c.cone_axis = axis;
    DogfightEnv env(c);
    physics::QuadrotorState a = Drone({0, 0, 40}, 0.0);
    a.q_WB = math::QuatFromEuler(0.0, 0.3, 0.0);
    env.ResetTo(a, Drone({10, 0, 36.9}, kPi / 2));
    env.Step(Zero());
    EXPECT_EQ(env.locking(kTrainee), std::string(axis) == "body") << axis;
  }
}

// ----------------------------------------------------------------------- health

TEST(DogfightEnv, HealthDrainsOnePerTickInTheConeAndResetsWhenItLeaves) {
  DogfightConfig c = Unshaped();
  for (auto& g : c.generations) g.health = 40;
  DogfightEnv env(c);
  // The trainer 10 m ahead of the trainee, 2 m off axis (cone radius 2.67 m there), drifting
  // out sideways at 2 m/s: a few ticks inside, then out.
  env.ResetTo(Drone({0, 0, 40}, 0.0), Drone({10, 2.0, 40}, kPi / 2, {0, 2.0, 0}));
  EXPECT_EQ(env.health(kTrainer), 40);
  int inside = 0;
  bool left = false;
  for (int t = 0; t < 40 && !left; ++t) {
    env.Step(Zero());
    const auto& me = env.world().state(kTrainee);
    const bool expect = InsideCone(me.p_WB, ConeAxisOf(ConeAxis::kHeading, me.q_WB),
                                   env.world().state(kTrainer).p_WB, 15, 4);
    ASSERT_EQ(env.locking(kTrainee), expect) << "tick " << t;
    if (expect) {
      ++inside;
      ASSERT_EQ(env.health(kTrainer), 40 - inside) << "tick " << t;
    } else {
      left = true;
      EXPECT_EQ(env.health(kTrainer), 40) << "reset to full on leaving";
    }
    EXPECT_EQ(env.health(kTrainee), 40);  // the trainer never sees the trainee
  }
  EXPECT_GE(inside, 3);
  EXPECT_TRUE(left);
  EXPECT_FALSE(env.done());
  // The trainer flies on out of the cone: health stays full (no drain resumes).
  for (int t = 0; t < 5; ++t) env.Step(Zero());
  EXPECT_EQ(env.health(kTrainer), 40);
}

// ----------------------------------------------------------------------- termination cases

struct CaseResult {
  Termination term;
  StepOutcome outcome;
  std::array<float, 2> rewards;
  EpisodeStats stats;
};

CaseResult Play(DogfightEnv& env, const physics::QuadrotorState& a,
                const physics::QuadrotorState& b, int limit = 2000) {
  env.ResetTo(a, b);
  const StepOutcome o = RunToEnd(env, limit);
  EXPECT_TRUE(env.done());
  return {env.termination(), o, {env.rewards()[0], env.rewards()[1]}, env.Episode()};
}

void ExpectVictor(const CaseResult& r, int victor, const DogfightConfig& c) {
  const float tp = static_cast<float>(c.reward.time_penalty);
  EXPECT_EQ(Victor(r.term), victor);
  EXPECT_EQ(r.outcome.win, victor == kTrainee);
  EXPECT_EQ(r.outcome.loss, victor == kTrainer);
  EXPECT_EQ(r.stats.win, victor == kTrainee);
  EXPECT_EQ(r.stats.loss, victor == kTrainer);
  const float win = static_cast<float>(c.reward.win) - tp;
  const float loss = static_cast<float>(c.reward.loss) - tp;
  EXPECT_FLOAT_EQ(r.rewards[kTrainee], victor == kTrainee ? win : loss);
  EXPECT_FLOAT_EQ(r.rewards[kTrainer], victor == kTrainer ? win : loss);
  EXPECT_EQ(r.stats.extra[kCaseStat], static_cast<int>(r.term));
  EXPECT_EQ(r.stats.extra[kConfrontationStat], IsConfrontation(r.term) ? 1.0 : 0.0);
}

TEST(DogfightEnv, Case1TrainerCrashIsATraineeWin) {
  const DogfightConfig c = Unshaped();
  DogfightEnv env(c);
  // The trainer dives into the ground from 2 m; the trainee hovers 20 m away facing away.
  const CaseResult r = Play(env, Drone({0, 0, 40}, kPi), Drone({20, 0, 2}, 0.0, {0, 0, -5}));
  EXPECT_EQ(r.term, Termination::kTrainerCrash);
  EXPECT_TRUE(r.outcome.terminated);
  EXPECT_FALSE(r.outcome.truncated);
  EXPECT_TRUE(env.crashed(kTrainer));
  EXPECT_FALSE(env.crashed(kTrainee));
  EXPECT_LT(r.stats.length, 50);
  ExpectVictor(r, kTrainee, c);
}

TEST(DogfightEnv, Case2TraineeCrashIsATrainerWin) {
  const DogfightConfig c = Unshaped();
  DogfightEnv env(c);
  const CaseResult r = Play(env, Drone({0, 0, 2}, 0.0, {0, 0, -5}), Drone({20, 0, 40}, 0.0));
  EXPECT_EQ(r.term, Termination::kTraineeCrash);
  EXPECT_TRUE(r.outcome.terminated);
  ExpectVictor(r, kTrainer, c);
}

TEST(DogfightEnv, LeavingTheArenaIsACrash) {
  const DogfightConfig c = Unshaped();
  DogfightEnv env(c);
  // Through the ceiling (120 m) at 8 m/s from 118 m.
  CaseResult r = Play(env, Drone({0, 0, 118}, 0.0, {0, 0, 8}), Drone({20, 0, 100}, kPi / 2));
  EXPECT_EQ(r.term, Termination::kTraineeCrash);
  // Through the side (|x| <= 150 m).
  r = Play(env, Drone({130, 0, 40}, kPi / 2), Drone({149, 0, 40}, 0.0, {8, 0, 0}));
  EXPECT_EQ(r.term, Termination::kTrainerCrash);
  EXPECT_GT(std::abs(env.world().state(kTrainer).p_WB.x()), 150.0);
}

TEST(DogfightEnv, BothCrashOnOneTickGoesToTheTrainer) {
  const DogfightConfig c = Unshaped();
  DogfightEnv env(c);
  const CaseResult r =
      Play(env, Drone({0, 0, 2}, 0.0, {0, 0, -5}), Drone({20, 0, 2}, 0.0, {0, 0, -5}));
  EXPECT_EQ(r.term, Termination::kTraineeCrash);
  EXPECT_TRUE(env.crashed(kTrainee));
  EXPECT_TRUE(env.crashed(kTrainer));
  ExpectVictor(r, kTrainer, c);
}

TEST(DogfightEnv, DroneCollisionCrashesBothAndBeatsTheLock) {
  DogfightConfig c = Unshaped();
  DogfightEnv env(c);
  // 0.3 m apart (collision spheres 0.25 m each), each inside the other's cone.
  CaseResult r = Play(env, Drone({0, 0, 40}, 0.0), Drone({0.3, 0, 40}, kPi));
  EXPECT_EQ(r.term, Termination::kTraineeCrash);
  EXPECT_EQ(r.stats.length, 1);
  EXPECT_TRUE(env.crashed(kTrainer));
  c.drone_collisions = false;
  DogfightEnv off(c);
  r = Play(off, Drone({0, 0, 40}, 0.0), Drone({0.3, 0, 40}, kPi));
  EXPECT_EQ(r.term, Termination::kBothInterdict);
}

TEST(DogfightEnv, Case3TimeOutIsATrainerWinTruncatedByDefault) {
  for (bool terminates : {false, true}) {
    DogfightConfig c = Unshaped();
    c.episode_s = 0.2;  // 10 ticks
    c.time_out_terminates = terminates;
    DogfightEnv env(c);
    // 30 m apart, back to back.
    const CaseResult r = Play(env, Drone({0, 0, 40}, kPi), Drone({30, 0, 40}, 0.0));
    EXPECT_EQ(r.term, Termination::kTimeOut);
    EXPECT_EQ(r.stats.length, 10);
    EXPECT_EQ(r.outcome.truncated, !terminates);
    EXPECT_EQ(r.outcome.terminated, terminates);
    ExpectVictor(r, kTrainer, c);
  }
}

TEST(DogfightEnv, Case4SeparationBeyondTheTerminationDistance) {
  const DogfightConfig c = Unshaped();
  DogfightEnv env(c);
  // The trainer at 99 m flying away at 5 m/s crosses 100 m (generation 1) in ~10 ticks.
  const CaseResult r = Play(env, Drone({-50, 0, 40}, kPi), Drone({49, 0, 40}, 0.0, {5, 0, 0}));
  EXPECT_EQ(r.term, Termination::kDistance);
  EXPECT_TRUE(r.outcome.terminated);
  EXPECT_LT(r.stats.length, 20);
  EXPECT_GT((env.world().state(kTrainer).p_WB - env.world().state(kTrainee).p_WB).norm(), 100.0);
  ExpectVictor(r, kTrainer, c);
  // Generation 2's row (70 m) ends the same flight from 69 m.
  DogfightEnv g2(c);
  g2.set_generation(2);
  const CaseResult r2 = Play(g2, Drone({-20, 0, 40}, kPi), Drone({49, 0, 40}, 0.0, {5, 0, 0}));
  EXPECT_EQ(r2.term, Termination::kDistance);
  EXPECT_LT(r2.stats.length, 20);
}

TEST(DogfightEnv, Case5TraineeInterdictsTheTrainer) {
  const DogfightConfig c = Unshaped();
  DogfightEnv env(c);
  // The trainer 10 m straight ahead of the trainee, facing away: 3 ticks of lock (3 HP).
  const CaseResult r = Play(env, Drone({0, 0, 40}, 0.0), Drone({10, 0, 40}, 0.0));
  EXPECT_EQ(r.term, Termination::kTraineeInterdicts);
  EXPECT_EQ(r.stats.length, 3);
  EXPECT_EQ(env.health(kTrainer), 0);
  EXPECT_EQ(env.health(kTrainee), 3);
  EXPECT_EQ(r.stats.extra[kLockTicksStat], 3.0);
  EXPECT_NEAR(r.stats.extra[kMinDistanceStat], 10.0, 0.05);
  EXPECT_TRUE(r.outcome.terminated);
  ExpectVictor(r, kTrainee, c);
}

TEST(DogfightEnv, Case6TrainerInterdictsTheTrainee) {
  const DogfightConfig c = Unshaped();
  DogfightEnv env(c);
  const CaseResult r = Play(env, Drone({10, 0, 40}, 0.0), Drone({0, 0, 40}, 0.0));
  EXPECT_EQ(r.term, Termination::kTrainerInterdicts);
  EXPECT_EQ(r.stats.length, 3);
  EXPECT_EQ(r.stats.extra[kLockTicksStat], 0.0);
  ExpectVictor(r, kTrainer, c);
}

TEST(DogfightEnv, Case7SimultaneousInterdictionsGoToTheTrainer) {
  const DogfightConfig c = Unshaped();
  DogfightEnv env(c);
  // Face to face, 10 m apart.
  const CaseResult r = Play(env, Drone({0, 0, 40}, 0.0), Drone({10, 0, 40}, kPi));
  EXPECT_EQ(r.term, Termination::kBothInterdict);
  EXPECT_EQ(r.stats.length, 3);
  EXPECT_EQ(env.health(kTrainer), 0);
  EXPECT_EQ(env.health(kTrainee), 0);
  ExpectVictor(r, kTrainer, c);
}

TEST(DogfightEnv, HealthOfTheGenerationSetsTheLockLength) {
  const DogfightConfig c = Unshaped();
  DogfightEnv env(c);
  const int expected[6] = {3, 3, 4, 5, 7, 7};
  for (int g = 1; g <= 6; ++g) {
    env.set_generation(g);
    const CaseResult r = Play(env, Drone({0, 0, 40}, 0.0), Drone({10, 0, 40}, 0.0));
    EXPECT_EQ(env.episode_generation(), g);
    EXPECT_EQ(env.row().health, expected[g - 1]);
    EXPECT_EQ(r.term, Termination::kTraineeInterdicts) << g;
    EXPECT_EQ(r.stats.length, expected[g - 1]) << "generation " << g;
  }
}

TEST(DogfightEnv, AGenerationChangeAppliesFromTheNextEpisode) {
  DogfightEnv env(Unshaped());
  env.ResetTo(Drone({0, 0, 40}, kPi), Drone({30, 0, 40}, 0.0));
  env.set_generation(3);
  EXPECT_EQ(env.generation(), 3);
  EXPECT_EQ(env.row().health, 3);  // still generation 1's row
  EXPECT_EQ(env.row().termination_distance_m, 100.0);
  Rng rng(1, 0);
  env.Reset(rng);
  EXPECT_EQ(env.row().health, 4);
  EXPECT_EQ(env.row().termination_distance_m, 60.0);
  EXPECT_EQ(env.health(kTrainee), 4);
  EXPECT_EQ(env.health(kTrainer), 4);
  EXPECT_NE(ErrorOf([&] { env.set_generation(0); }).find("generation must be >= 1"),
            std::string::npos);
}

// ----------------------------------------------------------------------- rewards

TEST(DogfightEnv, ShapingRewardFollowsTheScheduleAndOnlyInGenerationOne) {
  const DogfightConfig c;  // shaping on, linear
  DogfightEnv env(c);
  // Back to back, 30 m apart: nothing ends the episode for a while.
  auto reward_at = [&](int ticks, float* r1) {
    env.ResetTo(Drone({0, 0, 40}, kPi), Drone({30, 0, 40}, 0.0));
    for (int t = 0; t < ticks; ++t) env.Step(Zero());
    *r1 = env.rewards()[kTrainer];
    return env.rewards()[kTrainee];
  };
  auto expected = [&](int t, double alpha) {
    const double d2 =
        (env.world().state(kTrainer).p_WB - env.world().state(kTrainee).p_WB).squaredNorm();
    return static_cast<float>(-c.reward.time_penalty - 0.001 * alpha * std::pow(0.99, t) * d2);
  };
  float r1 = 0;
  EXPECT_EQ(env.alpha(), 1.0);
  float r0 = reward_at(1, &r1);
  EXPECT_FLOAT_EQ(r0, expected(0, 1.0));  // t = 0 on the first tick: -0.005 - 0.9
  EXPECT_LT(r0, -0.85f);
  EXPECT_FLOAT_EQ(r1, r0);  // mirrored: the distance is the same for both
  r0 = reward_at(50, &r1);
  EXPECT_FLOAT_EQ(r0, expected(49, 1.0));
  env.set_training_step(1'600'000);  // half way down the linear ramp
  EXPECT_DOUBLE_EQ(env.alpha(), 0.5);
  r0 = reward_at(10, &r1);
  EXPECT_FLOAT_EQ(r0, expected(9, 0.5));
  env.set_training_step(1'700'000);
  EXPECT_EQ(env.alpha(), 0.0);
  r0 = reward_at(10, &r1);
  EXPECT_FLOAT_EQ(r0, -0.005f);
  // A shorter generation scales the schedule: 1 M steps -> half way at 800 k.
  env.set_generation_steps(1'000'000);
  env.set_training_step(800'000);
  EXPECT_DOUBLE_EQ(env.alpha(), 0.5);
  // Generation 2: no shaping at any step.
  env.set_training_step(0);
  env.set_generation(2);
  Rng rng(3, 0);
  env.Reset(rng);
  EXPECT_EQ(env.alpha(), 0.0);
  r0 = reward_at(5, &r1);
  EXPECT_FLOAT_EQ(r0, -0.005f);
  EXPECT_FLOAT_EQ(r1, -0.005f);
}

TEST(DogfightEnv, LiteralScheduleInTheEnv) {
  DogfightConfig c;
  c.shaping.anneal = "literal";
  DogfightEnv env(c);
  env.set_training_step(1'500'100);
  EXPECT_NEAR(env.alpha(), 0.95, 1e-12);
  env.set_training_step(1'500'448);
  EXPECT_EQ(env.alpha(), 0.0);
}

TEST(AimPotential, TailChaseIsFullScaleHeadOnAndAbreastAreZeroAndItIsAntisymmetric) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d a(0, 0, 40), b(20, 0, 40);
  EXPECT_DOUBLE_EQ(AimPotential(a, x, b, x, 10.0), 10.0);   // b ahead of a, a behind b
  EXPECT_DOUBLE_EQ(AimPotential(b, x, a, x, 10.0), -10.0);  // the same pair seen from b
  EXPECT_DOUBLE_EQ(AimPotential(a, x, b, -x, 10.0), 0.0);   // head-on: both aim
  EXPECT_DOUBLE_EQ(AimPotential(a, -x, b, x, 10.0), 0.0);   // back to back: neither
  EXPECT_NEAR(AimPotential(a, y, b, y, 10.0), 0.0, 1e-12);  // abreast
  // a aims at b, b flies across (90°): half the scale.
  EXPECT_NEAR(AimPotential(a, x, b, y, 10.0), 5.0, 1e-12);
  // 60° off a's nose, b flying away from a: (cos 60° + 1) / 2.
  const Eigen::Vector3d off(std::cos(kPi / 3), std::sin(kPi / 3), 0);
  EXPECT_NEAR(AimPotential(a, off, b, x, 10.0), 7.5, 1e-12);
  EXPECT_EQ(AimPotential(a, x, a, x, 10.0), 0.0);  // coincident
  EXPECT_EQ(AimPotential(a, x, Eigen::Vector3d(NAN, 0, 40), x, 10.0), 0.0);
}

TEST(DogfightEnv, AimShapingIsTheDiscountedPotentialDifferenceMirroredAndZeroAtTheEnd) {
  DogfightConfig plain = Unshaped();
  DogfightConfig aimed = plain;
  aimed.aim_shaping.scale = 10.0;
  aimed.aim_shaping.gamma = 0.9;
  DogfightEnv a(plain), b(aimed);
  // The trainee 12 m behind the trainer, both heading +x: the trainee interdicts it after 3
  // ticks; until then Φ stays near +10 (neither moves much).
  const auto trainee = Drone({0, 0, 40}, 0.0), trainer = Drone({12, 0, 40}, 0.0);
  a.ResetTo(trainee, trainer);
  b.ResetTo(trainee, trainer);
  const auto& s = b.world();
  auto phi = [&] {
    return AimPotential(s.state(kTrainee).p_WB, ConeAxisOf(ConeAxis::kHeading, s.state(kTrainee).q_WB),
                        s.state(kTrainer).p_WB, ConeAxisOf(ConeAxis::kHeading, s.state(kTrainer).q_WB),
                        10.0);
  };
  double phi0 = phi();
  EXPECT_NEAR(phi0, 10.0, 1e-6);
  a.Step(Zero());
  b.Step(Zero());
  ASSERT_FALSE(b.done());
  const double f = 0.9 * phi() - phi0;  // ≈ −1: γΦ' − Φ with Φ ≈ 10
  EXPECT_NEAR(b.rewards()[kTrainee] - a.rewards()[kTrainee], f, 1e-4);
  EXPECT_NEAR(b.rewards()[kTrainer] - a.rewards()[kTrainer], -f, 1e-4);
  EXPECT_LT(f, -0.9);
  // The last step: the terminal state's potential is 0, so F = −Φ(s).
  phi0 = phi();
  while (!b.done()) {
    phi0 = phi();
    a.Step(Zero());
    b.Step(Zero());
  }
  EXPECT_EQ(b.termination(), Termination::kTraineeInterdicts);
  EXPECT_NEAR(b.rewards()[kTrainee] - a.rewards()[kTrainee], -phi0, 1e-4);
  EXPECT_NEAR(b.rewards()[kTrainer] - a.rewards()[kTrainer], phi0, 1e-4);
  // The description names the shaping only when it is on.
  EXPECT_NE(b.spec().rewards.find("cos ATA"), std::string::npos);
  EXPECT_EQ(a.spec().rewards.find("cos ATA"), std::string::npos);
}

TEST(DogfightEnv, AimShapingTelescopesOverAnEpisodeWithoutDiscount) {
  // γ = 1: the shaping of a whole terminated episode sums to −Φ(s0), whatever happened.
  DogfightConfig plain = Unshaped();
  plain.action.repeat = 5;
  plain.episode_s = 4.0;              // 40 steps of 5 ticks
  plain.time_out_terminates = true;   // so the last state is terminal (Φ = 0)
  DogfightConfig aimed = plain;
  aimed.aim_shaping.scale = 7.0;
  aimed.aim_shaping.gamma = 1.0;
  DogfightEnv a(plain), b(aimed);
  // 32 m apart, the trainer broadside, the trainee turning all episode: Φ changes every
  // step and no lock ends the episode before its time-out.
  const auto trainee = Drone({0, 0, 40}, 0.3), trainer = Drone({30, 10, 40}, kPi / 2);
  a.ResetTo(trainee, trainer);
  b.ResetTo(trainee, trainer);
  const double phi0 = AimPotential(trainee.p_WB, ConeAxisOf(ConeAxis::kHeading, trainee.q_WB),
                                   trainer.p_WB, ConeAxisOf(ConeAxis::kHeading, trainer.q_WB), 7.0);
  std::vector<float> act = Zero();
  act[3] = -0.3f;  // the trainee yaws right
  double sum = 0;
  StepOutcome o;
  while (!b.done()) {
    a.Step(act);
    o = b.Step(act);
    sum += b.rewards()[kTrainee] - a.rewards()[kTrainee];
  }
  ASSERT_TRUE(o.terminated);
  EXPECT_EQ(b.termination(), Termination::kTimeOut);
  EXPECT_NEAR(sum, -phi0, 1e-3);
  EXPECT_NE(phi0, 0.0);
}

TEST(DogfightEnv, TeamRewardIsTheTraineesReturn) {
  const DogfightConfig c = Unshaped();
  DogfightEnv env(c);
  const CaseResult r = Play(env, Drone({0, 0, 40}, 0.0), Drone({10, 0, 40}, 0.0));
  EXPECT_NEAR(r.stats.team_reward, 100.0 - 3 * 0.005, 1e-4);
}

// ----------------------------------------------------------------------- actions

TEST(DogfightEnv, ActionsMoveTheSetPointsWithinTheirLimits) {
  DogfightEnv env(Unshaped());
  env.ResetTo(Drone({0, 0, 40}, 0.5), Drone({30, 0, 40}, 3.1));
  EXPECT_EQ(env.velocity_setpoint(kTrainee), Eigen::Vector3d::Zero());
  EXPECT_NEAR(env.yaw_setpoint(kTrainee), 0.5, 1e-12);
  // Full action; out-of-range components are clipped to ±1.
  env.Step(std::vector<float>{1, -1, 0.5f, 1, 5, -7, 0.25f, 3});
  const double dyaw = 5.0 * kPi / 180.0;
  EXPECT_NEAR(env.velocity_setpoint(kTrainee).x(), 0.2, 1e-12);
  EXPECT_NEAR(env.velocity_setpoint(kTrainee).y(), -0.2, 1e-12);
  EXPECT_NEAR(env.velocity_setpoint(kTrainee).z(), 0.1, 1e-12);
  EXPECT_NEAR(env.yaw_setpoint(kTrainee), 0.5 + dyaw, 1e-12);
  EXPECT_NEAR(env.velocity_setpoint(kTrainer).x(), 0.2, 1e-12);
  EXPECT_NEAR(env.velocity_setpoint(kTrainer).y(), -0.2, 1e-12);
  EXPECT_NEAR(env.velocity_setpoint(kTrainer).z(), 0.05, 1e-12);
  // The trainer's yaw wraps through π.
  EXPECT_NEAR(env.yaw_setpoint(kTrainer), 3.1 + dyaw - 2 * kPi, 1e-12);
  EXPECT_EQ(env.sanitized_actions(), 0);
  // 100 ticks of full −x (away from the trainer): capped at max_speed_mps (10).
  for (int t = 0; t < 100; ++t) env.Step(std::vector<float>{-1, 0, 0, 0, 1, 1, 0, 0});
  ASSERT_FALSE(env.done());
  EXPECT_NEAR(env.velocity_setpoint(kTrainee).norm(), 10.0, 1e-9);
  EXPECT_NEAR(env.velocity_setpoint(kTrainee).x(), -10.0, 0.01);
  // The trainer's cap scales along the direction (x and y grew alike, −0.2 start offset).
  EXPECT_NEAR(env.velocity_setpoint(kTrainer).norm(), 10.0, 1e-9);
  EXPECT_NEAR(env.velocity_setpoint(kTrainer).x(), env.velocity_setpoint(kTrainer).y(), 0.3);
}

TEST(DogfightEnv, HeadingFrameActionsTurnWithTheDronesYaw) {
  DogfightConfig c = Unshaped();
  c.action.frame = "heading";
  DogfightEnv env(c);
  // The trainee faces +y (yaw π/2), the trainer −x (yaw π).
  env.ResetTo(Drone({0, 0, 40}, 0.5 * kPi), Drone({30, 0, 40}, kPi));
  // Forward and up for the trainee; left for the trainer.
  env.Step(std::vector<float>{1, 0, 0.5f, 0, 0, 1, 0, 0});
  const Eigen::Vector3d v0 = env.velocity_setpoint(kTrainee), v1 = env.velocity_setpoint(kTrainer);
  // Spawned at rest and hovering, so each yaw is still its spawn yaw on the first tick.
  EXPECT_NEAR(v0.x(), 0.0, 1e-6);
  EXPECT_NEAR(v0.y(), 0.2, 1e-6);
  EXPECT_NEAR(v0.z(), 0.1, 1e-12);
  EXPECT_NEAR(v1.x(), 0.0, 1e-6);  // left of −x is −y
  EXPECT_NEAR(v1.y(), -0.2, 1e-6);
  EXPECT_NEAR(v1.z(), 0.0, 1e-12);
  // The world frame (default) reads the same action along world axes.
  DogfightEnv world(Unshaped());
  world.ResetTo(Drone({0, 0, 40}, 0.5 * kPi), Drone({30, 0, 40}, kPi));
  world.Step(std::vector<float>{1, 0, 0.5f, 0, 0, 1, 0, 0});
  EXPECT_NEAR(world.velocity_setpoint(kTrainee).x(), 0.2, 1e-12);
  EXPECT_NEAR(world.velocity_setpoint(kTrainer).y(), 0.2, 1e-12);
  // An unknown frame is refused, naming the choices.
  c.action.frame = "body";
  EXPECT_NE(ErrorOf([&] { DogfightEnv bad(c); }).find("action.frame must be one of world, heading"),
            std::string::npos);
}

TEST(DogfightEnv, ActionRepeatEqualsTheSameActionOnEveryTick) {
  // Shaped, so the summed reward is checked as well as the terminal one.
  DogfightConfig one;
  DogfightConfig five = one;
  five.action.repeat = 5;
  EXPECT_EQ(five.max_steps(), 300);
  DogfightEnv a(one), b(five);
  EXPECT_EQ(b.spec().max_ticks, 300);
  EXPECT_NEAR(b.spec().dt_s, 0.1, 1e-12);
  const auto t0 = Drone({0, 0, 40}, 0.3), t1 = Drone({20, 5, 42}, 2.0);
  a.ResetTo(t0, t1);
  b.ResetTo(t0, t1);
  const std::vector<float> act = {0.5f, -0.25f, 0.1f, 1, -1, 0.3f, 0, -0.5f};
  for (int step = 0; step < 8; ++step) {
    double summed = 0;
    for (int k = 0; k < 5; ++k) {
      a.Step(act);
      summed += a.rewards()[kTrainee];
    }
    b.Step(act);
    EXPECT_EQ(a.world().StateHash(), b.world().StateHash()) << "step " << step;
    EXPECT_EQ(a.tick(), b.tick());
    EXPECT_NEAR(b.rewards()[kTrainee], summed, 1e-4 * std::abs(summed));
  }
  // A lock ends the episode on its tick, inside a held step: 3 ticks of lock, not 5.
  DogfightEnv c(five);
  c.ResetTo(Drone({0, 0, 40}, 0.0), Drone({10, 0, 40}, 0.0));
  const StepOutcome o = c.Step(Zero());
  EXPECT_TRUE(o.terminated);
  EXPECT_EQ(c.tick(), 3);
  EXPECT_EQ(c.Episode().extra[kCaseStat], static_cast<double>(Termination::kTraineeInterdicts));
}

TEST(DogfightEnv, TheDroneFollowsItsVelocitySetPointHeadless) {
  DogfightEnv env(Unshaped());
  env.ResetTo(Drone({0, 0, 40}, 0.0), Drone({0, 40, 40}, 0.0));
  // 20 ticks of +y for the trainee while turning its yaw by +5° per tick: it flies +y
  // (world, headless) while its nose turns.
  for (int t = 0; t < 20; ++t) env.Step(std::vector<float>{0, 1, 0, 1, 0, 0, 0, 0});
  for (int t = 0; t < 100; ++t) env.Step(Zero());
  const auto& x = env.world().state(kTrainee);
  EXPECT_NEAR(x.v_WB.y(), 4.0, 0.5);
  EXPECT_NEAR(x.v_WB.x(), 0.0, 0.5);
  EXPECT_NEAR(math::YawOf(x.q_WB), 20 * 5.0 * kPi / 180.0, 0.05);
}

TEST(DogfightEnv, NonFiniteActionsAreZeroedAndCounted) {
  DogfightEnv env(Unshaped());
  env.ResetTo(Drone({0, 0, 40}, 0.0), Drone({30, 0, 40}, 0.0));
  env.Step(std::vector<float>{kNaN, kInf, 1, -kInf, 0, 0, 0, 0});
  EXPECT_EQ(env.velocity_setpoint(kTrainee), Eigen::Vector3d(0, 0, 0.2));
  EXPECT_EQ(env.yaw_setpoint(kTrainee), 0.0);
  EXPECT_EQ(env.sanitized_actions(), 1);
  env.Step(std::vector<float>{kNaN, 0, 0, 0, 0, 0, 0, kNaN});
  EXPECT_EQ(env.sanitized_actions(), 3);  // one per agent with a bad component
  EXPECT_TRUE(env.world().state(kTrainee).p_WB.allFinite());
  EXPECT_TRUE(env.velocity_setpoint(kTrainer).allFinite());
  // Wrong sizes and stepping a finished episode are errors.
  EXPECT_NE(ErrorOf([&] { env.Step(std::vector<float>(4, 0.f)); }).find("expected 8"),
            std::string::npos);
  DogfightEnv done(Unshaped());
  EXPECT_NE(ErrorOf([&] { done.Step(Zero()); }).find("call Reset"), std::string::npos);
}

// ----------------------------------------------------------------------- observations

TEST(DogfightEnv, WorldObservationIsOwnFirstAndNormalised) {
  DogfightEnv env(Unshaped());
  const EnvSpec& spec = env.spec();
  ASSERT_EQ(spec.agents_per_env, 2);
  ASSERT_EQ(spec.obs_numbers(), 16);
  ASSERT_EQ(spec.teams, (std::vector<std::string>{"trainee", "trainer"}));
  env.ResetTo(Drone({15, -30, 60}, kPi / 2, {5, 0, -2.5}), Drone({-75, 30, 30}, -kPi / 4));
  Obs o(spec);
  env.WriteObservation(o.view);
  // Trainee's own numbers: position / (150, 150, 60) around (0, 0, 60), velocity / 10,
  // yaw / π, health 3/3.
  EXPECT_NEAR(o.at(kSelf, kTrainee, 0), 0.1, 1e-6);
  EXPECT_NEAR(o.at(kSelf, kTrainee, 1), -0.2, 1e-6);
  EXPECT_NEAR(o.at(kSelf, kTrainee, 2), 0.0, 1e-6);
  EXPECT_NEAR(o.at(kSelf, kTrainee, 3), 0.5, 1e-6);
  EXPECT_NEAR(o.at(kSelf, kTrainee, 5), -0.25, 1e-6);
  EXPECT_NEAR(o.at(kSelf, kTrainee, 6), 0.5, 1e-6);
  EXPECT_EQ(o.at(kSelf, kTrainee, 7), 1.0f);
  EXPECT_NEAR(o.at(kOpponent, kTrainee, 0), -0.5, 1e-6);
  EXPECT_NEAR(o.at(kOpponent, kTrainee, 2), -0.5, 1e-6);
  EXPECT_NEAR(o.at(kOpponent, kTrainee, 6), -0.25, 1e-6);
  // Mirrored: each agent's opponent block is the other's self block.
  for (int k = 0; k < kDroneObsDim; ++k) {
    EXPECT_EQ(o.at(kOpponent, kTrainee, k), o.at(kSelf, kTrainer, k)) << k;
    EXPECT_EQ(o.at(kOpponent, kTrainer, k), o.at(kSelf, kTrainee, k)) << k;
  }
  // Health drops into the observation.
  env.ResetTo(Drone({0, 0, 40}, 0.0), Drone({10, 0, 40}, 0.0));
  env.Step(Zero());
  env.WriteObservation(o.view);
  EXPECT_NEAR(o.at(kSelf, kTrainer, 7), 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(o.at(kOpponent, kTrainee, 7), 2.0 / 3.0, 1e-6);
  EXPECT_EQ(o.at(kSelf, kTrainee, 7), 1.0f);
}

TEST(DogfightEnv, SetpointFieldShowsTheOwnSetPointsOnlyWhenAsked) {
  DogfightConfig c = Unshaped();
  c.obs.frame = "egocentric";
  c.obs.setpoints = true;
  c.action.frame = "heading";
  DogfightEnv env(c);
  ASSERT_EQ(env.spec().obs.size(), 3u);
  EXPECT_EQ(env.spec().obs[kSetpoint].name, "setpoint");
  EXPECT_EQ(env.spec().obs_numbers(), 20);
  EXPECT_EQ(DogfightObsDim(c), 20);
  EXPECT_EQ(DogfightObsDim(Unshaped()), 16);
  // The trainee faces +y flying 3 m/s forward; the trainer faces +x flying 1 m/s.
  env.ResetTo(Drone({0, 0, 40}, kPi / 2, {0, 3, 0}), Drone({-5, 30, 42}, 0.0, {1, 0, 0}));
  Obs o(env.spec());
  auto sp = [&](int agent, int k) { return o.data[kSetpoint][agent * kSetpointObsDim + k]; };
  env.WriteObservation(o.view);
  EXPECT_NEAR(sp(kTrainee, 0), 0.3, 1e-6);  // set-points start at the state: 3 m/s forward
  EXPECT_NEAR(sp(kTrainee, 1), 0.0, 1e-6);
  EXPECT_NEAR(sp(kTrainee, 3), 0.0, 1e-6);
  EXPECT_NEAR(sp(kTrainer, 0), 0.1, 1e-6);
  // The trainee speeds up (+0.2 m/s) and turns its yaw set-point left by 5° on one tick:
  // the set-point leads the heading, which has only begun to turn.
  std::vector<float> a = Zero();
  a[0] = 1.f;
  a[3] = 1.f;
  env.Step(a);
  env.WriteObservation(o.view);
  EXPECT_NEAR(sp(kTrainee, 0), 0.32, 0.002);
  EXPECT_GT(sp(kTrainee, 3), 0.5f * 5.f / 180.f);
  EXPECT_LE(sp(kTrainee, 3), 5.f / 180.f + 1e-6f);
  EXPECT_NEAR(sp(kTrainer, 3), 0.0, 1e-6);
  // World frame: world ENU components.
  c.obs.frame = "world";
  DogfightEnv world(c);
  world.ResetTo(Drone({0, 0, 40}, kPi / 2, {0, 3, 0}), Drone({-5, 30, 42}, 0.0, {1, 0, 0}));
  Obs w(world.spec());
  world.WriteObservation(w.view);
  EXPECT_NEAR(w.data[kSetpoint][1], 0.3, 1e-6);  // trainee: +y
  EXPECT_NEAR(w.data[kSetpoint][kSetpointObsDim + 0], 0.1, 1e-6);  // trainer: +x
}

TEST(DogfightEnv, EgocentricObservationIsInTheHeadingFrame) {
  DogfightConfig c = Unshaped();
  c.obs.frame = "egocentric";
  DogfightEnv env(c);
  // The trainee faces +y; the trainer 10 m ahead of it and 5 m to its left (−x), 2 m up.
  env.ResetTo(Drone({0, 0, 40}, kPi / 2, {0, 3, 0}), Drone({-5, 10, 42}, 0.0, {1, 0, 0}));
  Obs o(env.spec());
  env.WriteObservation(o.view);
  EXPECT_NEAR(o.at(kOpponent, kTrainee, 0), 0.10, 1e-6);  // forward / 100 m
  EXPECT_NEAR(o.at(kOpponent, kTrainee, 1), 0.05, 1e-6);  // left
  EXPECT_NEAR(o.at(kOpponent, kTrainee, 2), 0.02, 1e-6);  // up
  EXPECT_NEAR(o.at(kOpponent, kTrainee, 3), 0.0, 1e-6);   // +x velocity = rightward
  EXPECT_NEAR(o.at(kOpponent, kTrainee, 4), -0.1, 1e-6);
  EXPECT_NEAR(o.at(kOpponent, kTrainee, 6), -0.5, 1e-6);  // yaw 0 − π/2
  EXPECT_NEAR(o.at(kSelf, kTrainee, 3), 0.3, 1e-6);        // own velocity: forward 3 m/s
  EXPECT_NEAR(o.at(kSelf, kTrainee, 4), 0.0, 1e-6);
  EXPECT_NEAR(o.at(kSelf, kTrainee, 6), 0.5, 1e-6);        // own yaw stays world
  // The trainer faces +x and sees the trainee at (5, −10, −2) in its heading frame.
  EXPECT_NEAR(o.at(kOpponent, kTrainer, 0), 0.05, 1e-6);
  EXPECT_NEAR(o.at(kOpponent, kTrainer, 1), -0.10, 1e-6);
  EXPECT_NEAR(o.at(kOpponent, kTrainer, 2), -0.02, 1e-6);
}

// ----------------------------------------------------------------------- reset, determinism

TEST(DogfightEnv, SpawnsAlternateCubesWithRandomPosesInside) {
  const DogfightConfig c;
  DogfightEnv env(c);
  Rng rng(9, 0);
  double yaw_min = 10, yaw_max = -10;
  for (int e = 0; e < 40; ++e) {
    env.Reset(rng);
    const double sign = e % 2 == 0 ? -1.0 : 1.0;  // the trainee's cube: A (−x) in even episodes
    for (int i = 0; i < kNumAgents; ++i) {
      const auto& x = env.world().state(i);
      const double cx = (i == kTrainee ? sign : -sign) * 12.5;
      EXPECT_LE(std::abs(x.p_WB.x() - cx), 10.0) << e << " " << i;
      EXPECT_LE(std::abs(x.p_WB.y()), 10.0);
      EXPECT_LE(std::abs(x.p_WB.z() - 40.0), 10.0);
      EXPECT_EQ(x.v_WB, Eigen::Vector3d::Zero());
      const double yaw = math::YawOf(x.q_WB);
      yaw_min = std::min(yaw_min, yaw);
      yaw_max = std::max(yaw_max, yaw);
      EXPECT_EQ(env.health(i), 3);
      EXPECT_NEAR(env.yaw_setpoint(i), yaw, 1e-12);
    }
    EXPECT_EQ(env.episodes(), e + 1);
    EXPECT_EQ(env.tick(), 0);
    EXPECT_FALSE(env.done());
  }
  EXPECT_LT(yaw_min, -2.5);
  EXPECT_GT(yaw_max, 2.5);
}

// `ticks` steps of seeded random actions (auto-reset); the hash and reward after each.
std::vector<uint64_t> Rollout(uint64_t seed, int ticks) {
  DogfightEnv env(DogfightConfig{});
  Rng rng(seed, 0), act(seed, 1);
  env.Reset(rng);
  std::vector<uint64_t> hashes;
  std::vector<float> a(8);
  for (int t = 0; t < ticks; ++t) {
    for (float& x : a) x = static_cast<float>(act.Uniform(-1, 1));
    env.Step(a);
    hashes.push_back(env.StateHash() ^ std::bit_cast<uint32_t>(env.rewards()[0]));
    if (env.done()) env.Reset(rng);
  }
  return hashes;
}

TEST(DogfightEnv, SameSeedSameEpisode) {
  const auto a = Rollout(21, 600), b = Rollout(21, 600), c = Rollout(22, 600);
  EXPECT_EQ(a, b);
  EXPECT_NE(a.back(), c.back());
  EXPECT_NE(a.front(), c.front());
}

TEST(DogfightEnv, StepAndWriteObservationAllocateNothing) {
  DogfightEnv env(Unshaped());
  Obs o(env.spec());
  Rng rng(4, 0);
  env.Reset(rng);
  const std::vector<float> a = {0.3f, -0.2f, 0.1f, 0.5f, -0.4f, 0.2f, 0.f, -0.3f};
  env.Step(a);
  const int64_t before = counterswarm::testing::AllocationCount();
  for (int t = 0; t < 200 && !env.done(); ++t) {
    env.Step(a);
    env.WriteObservation(o.view);
  }
  EXPECT_EQ(counterswarm::testing::AllocationCount(), before);
}

TEST(DogfightEnv, ResetToRefusesABadState) {
  DogfightEnv env(Unshaped());
  env.ResetTo(Drone({0, 0, 40}, 0.0), Drone({30, 0, 40}, 0.0));
  physics::QuadrotorState bad = Drone({30, 0, 40}, 0.0);
  bad.p_WB.x() = NAN;
  EXPECT_THROW(env.ResetTo(Drone({0, 0, 40}, 0.0), bad), Error);
  EXPECT_TRUE(env.done());
  EXPECT_THROW(env.Step(Zero()), Error);
}

// Every option's observation stays finite and inside the declared bounds over random play
// (the conformance suite checks the defaults only).
TEST(DogfightEnv, EveryOptionsObservationStaysInItsBounds) {
  for (const char* frame : {"world", "egocentric"}) {
    DogfightConfig c;
    c.obs.frame = frame;
    c.cone_axis = "body";
    c.episode_s = 4.0;
    DogfightEnv env(c);
    const EnvSpec& spec = env.spec();
    Obs o(spec);
    Rng rng(5, 0), act(5, 1);
    env.Reset(rng);
    std::vector<float> a(8);
    int episodes = 0;
    for (int t = 0; t < 3000; ++t) {
      for (float& x : a) x = static_cast<float>(act.Uniform(-1.5, 1.5));
      env.Step(a);
      env.WriteObservation(o.view);
      for (size_t f = 0; f < spec.obs.size(); ++f) {
        for (size_t k = 0; k < o.data[f].size(); ++k) {
          const float v = o.data[f][k];
          const size_t j = k % kDroneObsDim;
          ASSERT_TRUE(std::isfinite(v)) << frame << " " << spec.obs[f].name << k;
          ASSERT_GE(v, spec.obs[f].low[j]) << frame << " " << spec.obs[f].name << k;
          ASSERT_LE(v, spec.obs[f].high[j]) << frame << " " << spec.obs[f].name << k;
        }
      }
      if (env.done()) {
        ++episodes;
        env.Reset(rng);
      }
    }
    EXPECT_GT(episodes, 5) << frame;
  }
}

// Feasibility through the action interface: a scripted pursuer (match the opponent's
// altitude, close in to 8 m horizontally, turn the nose onto it) interdicts a hovering
// trainer from random spawns; the few losses are spawns where the trainer's random heading
// covers the approach (case 6) — the game works both ways.
TEST(DogfightEnv, AScriptedPursuerInterdictsAHoveringTrainer) {
  DogfightEnv env(DogfightConfig{});
  Rng rng(2024, 0);
  const double dv = 0.2, dyaw = 5.0 * kPi / 180.0;
  int wins = 0;
  for (int e = 0; e < 20; ++e) {
    env.Reset(rng);
    while (!env.done()) {
      const Eigen::Vector3d d = env.world().state(kTrainer).p_WB - env.world().state(kTrainee).p_WB;
      // The heading cone is horizontal (half angle atan(4 / 15) = 15°): match the altitude,
      // close in horizontally.
      const double horizontal = std::hypot(d.x(), d.y());
      Eigen::Vector3d v_des(0, 0, std::clamp(d.z(), -2.0, 2.0));
      if (horizontal > 8.0) v_des.head<2>() = 3.0 * d.head<2>() / horizontal;
      const Eigen::Vector3d dv_sp = v_des - env.velocity_setpoint(kTrainee);
      const double dy = math::WrapAngle(std::atan2(d.y(), d.x()) - env.yaw_setpoint(kTrainee));
      std::vector<float> a = Zero();
      for (int k = 0; k < 3; ++k) a[k] = static_cast<float>(std::clamp(dv_sp[k] / dv, -1.0, 1.0));
      a[3] = static_cast<float>(std::clamp(dy / dyaw, -1.0, 1.0));
      env.Step(a);
    }
    wins += env.termination() == Termination::kTraineeInterdicts;
  }
  EXPECT_GE(wins, 16);
}

// A league's view: E arenas in a BatchedEnv, two rows per arena (2e = trainee, 2e + 1 =
// trainer), per-agent rewards, auto-reset and the episode's statistics.
TEST(DogfightEnv, BatchedArenasGiveEachAgentItsRow) {
  constexpr int kEnvs = 3;
  std::vector<std::unique_ptr<Env>> envs;
  for (int e = 0; e < kEnvs; ++e) envs.push_back(std::make_unique<DogfightEnv>(Unshaped()));
  BatchedEnv batch(std::move(envs), 17);
  ASSERT_EQ(batch.num_rows(), 2 * kEnvs);
  BatchStorage s(batch.spec(), kEnvs);
  batch.Reset(s.buffers());
  // Arena 1: the trainee 10 m behind the trainer -> case 5 on the third tick.
  auto& arena = dynamic_cast<DogfightEnv&>(batch.env(1));
  arena.ResetTo(Drone({0, 0, 40}, 0.0), Drone({10, 0, 40}, 0.0));
  const std::vector<float> zero(static_cast<size_t>(kEnvs) * 8, 0.f);
  for (int t = 0; t < 3; ++t) batch.Step(zero, s.buffers());
  EXPECT_EQ(s.terminated()[1], 1);
  EXPECT_EQ(s.terminated()[0], 0);
  EXPECT_FLOAT_EQ(s.reward()[2], 100.f - 0.005f);   // arena 1's trainee
  EXPECT_FLOAT_EQ(s.reward()[3], -100.f - 0.005f);  // arena 1's trainer
  EXPECT_FLOAT_EQ(s.reward()[0], -0.005f);
  const std::vector<EpisodeStats> done = batch.TakeFinishedEpisodes();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].env, 1);
  EXPECT_TRUE(done[0].win);
  EXPECT_EQ(done[0].extra[kCaseStat], 5.0);
  // Final observation: the trainer's health 0 in both rows' views; live rows: a new
  // episode at full health.
  const int self = kSelf, opp = kOpponent;
  EXPECT_EQ(s.final_obs(opp)[2 * kDroneObsDim + 7], 0.f);     // arena 1, trainee's view
  EXPECT_EQ(s.final_obs(self)[3 * kDroneObsDim + 7], 0.f);    // arena 1, trainer's own
  EXPECT_EQ(s.obs(self)[3 * kDroneObsDim + 7], 1.f);
  EXPECT_EQ(arena.episodes(), 3);  // Reset, ResetTo, auto-reset
  EXPECT_EQ(arena.tick(), 0);
}

TEST(DogfightEnv, SpecIsTheCard) {
  DogfightEnv env(DogfightConfig{});
  const EnvSpec& s = env.spec();
  EXPECT_EQ(s.name, "dogfight");
  EXPECT_EQ(s.action.dim, 4);
  EXPECT_EQ(s.max_ticks, 1500);
  EXPECT_NEAR(s.dt_s, 0.02, 1e-12);
  EXPECT_EQ(s.episode_stats.size(), 4u);
  EXPECT_EQ(s.episode_stats[kCaseStat], "termination_case");
  EXPECT_NO_THROW(s.Validate());
  EXPECT_NE(s.Card().find("trainee"), std::string::npos);
  EXPECT_STREQ(TerminationName(Termination::kBothInterdict), "both_interdict");
}

}  // namespace
}  // namespace counterswarm::env::dogfight
