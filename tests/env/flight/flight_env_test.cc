// The flight-control env (issue 8): its spec and config, the physics seen through the env
// interface (hover, crash, bounds, time-out, each action level's direction in the frames of
// docs/frames.md), the reward's signs, the success statistic, NaN handling, allocation-free
// stepping, and scripted controllers that prove the success metric is reachable. The
// properties every env shares (bounds, determinism for any thread count, auto-reset) are in
// tests/env/core/conformance_test.cc.
#include "counterswarm/env/flight/flight_env.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "counterswarm/math/rotations.h"
#include "counterswarm/physics/airframe.h"
#include "support/allocation_counter.h"


namespace counterswarm::env::flight {
namespace {

// One env's observation, owned.
struct Obs {
  explicit Obs(const EnvSpec& spec) {
    for (const auto& f : spec.obs) data.emplace_back(static_cast<size_t>(f.size()), NAN);
    view.num_fields = static_cast<int>(data.size());
    for (size_t f = 0; f < data.size(); ++f) view.field[f] = data[f];
  }
  Eigen::Vector3d Vec(int f) const { return {data[f][0], data[f][1], data[f][2]}; }
  std::vector<std::vector<float>> data;
  ObsView view;
};

void ExpectInBounds(const EnvSpec& spec, const Obs& o) {
  for (size_t f = 0; f < spec.obs.size(); ++f) {
    for (size_t k = 0; k < o.data[f].size(); ++k) {
      const float v = o.data[f][k];
      ASSERT_TRUE(std::isfinite(v)) << spec.obs[f].name << "[" << k << "]";
      ASSERT_GE(v, spec.obs[f].low[k]) << spec.obs[f].name << "[" << k << "]";
      ASSERT_LE(v, spec.obs[f].high[k]) << spec.obs[f].name << "[" << k << "]";
    }
  }
}

physics::QuadrotorState AtRest(const FlightEnv& env, const Eigen::Vector3d& p, double yaw = 0) {
  return physics::HoveringState(env.world().airframe(0), p, yaw);
}

FlightConfig WithLevel(const std::string& level) {
  FlightConfig c;
  c.action.level = level;
  return c;
}

std::vector<float> Act(float a0, float a1, float a2, float a3) { return {a0, a1, a2, a3}; }

// ------------------------------------------------------------------------------ spec

TEST(FlightSpec, FieldsBoundsAndCard) {
  FlightConfig c;
  const EnvSpec spec = MakeEnvSpec(c);
  EXPECT_EQ(spec.name, "flight");
  EXPECT_EQ(spec.agents_per_env, 1);
  EXPECT_EQ(spec.teams, (std::vector<std::string>{"drone"}));
  ASSERT_EQ(spec.obs.size(), static_cast<size_t>(kNumFlightFields));
  EXPECT_EQ(spec.obs[kGoalError].name, "goal_error");
  EXPECT_EQ(spec.obs[kVelocity].name, "velocity");
  EXPECT_EQ(spec.obs[kRotation].name, "rotation");
  EXPECT_EQ(spec.obs[kBodyRates].name, "body_rates");
  EXPECT_EQ(spec.obs[kPrevAction].name, "prev_action");
  EXPECT_EQ(spec.obs_numbers(), 3 + 3 + 9 + 3 + 4);
  EXPECT_TRUE(std::isinf(spec.obs[kGoalError].high[0]));
  EXPECT_EQ(spec.obs[kRotation].low[4], -1.f);
  EXPECT_EQ(spec.obs[kRotation].high[8], 1.f);
  EXPECT_EQ(spec.obs[kPrevAction].high[3], 1.f);
  EXPECT_EQ(spec.action.dim, 4);
  EXPECT_EQ(spec.action.low, std::vector<float>(4, -1.f));
  EXPECT_EQ(spec.action.high, std::vector<float>(4, 1.f));
  EXPECT_DOUBLE_EQ(spec.dt_s, 0.02);
  EXPECT_EQ(spec.max_ticks, 300);
  EXPECT_EQ(c.success_tick(), 250);
  EXPECT_EQ(spec.episode_stats,
            (std::vector<std::string>{"final_distance_m", "final_speed_mps", "success", "crashed"}));
  const std::string card = spec.Card();
  EXPECT_NE(card.find("level rates"), std::string::npos) << card;
  EXPECT_NE(card.find("clip(0.587 + a[3] * 0.4, 0, 1)"), std::string::npos) << card;
  EXPECT_NE(card.find("truncated at 300 ticks"), std::string::npos) << card;
  EXPECT_NE(MakeEnvSpec(WithLevel("motors")).Card().find("level motors"), std::string::npos);
  EXPECT_TRUE(spec.SameLayout(MakeEnvSpec(WithLevel("velocity"))));
}

// ------------------------------------------------------------------------------ config

std::string ErrorOf(const std::string& toml) {
  try {
    config::FromString<FlightConfig>(toml, "test.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(FlightConfig, ValidationErrorsNameTheKey) {
  EXPECT_EQ(ErrorOf(""), "");
  EXPECT_NE(ErrorOf("[action]\nlevel = \"attitude\"").find("action.level"), std::string::npos);
  EXPECT_NE(ErrorOf("hold_s = 1.0").find("success_after_s"), std::string::npos);
  EXPECT_NE(ErrorOf("approach_s = 1.005").find("whole number of ticks"), std::string::npos);
  EXPECT_NE(ErrorOf("approach_s = -1.0").find("approach_s"), std::string::npos);
  EXPECT_NE(ErrorOf("goal_max_m = [1.0, 5.0, 2.0]").find("goal_min_m / goal_max_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start_min_m = [-1.0, -1.0, 0.05]").find("ground_height_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("goal_min_m = [2.0, -1.0, 1.0]").find("goal_min_m must be <= goal_max_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[reward]\ncrash = 5.0").find("reward.crash"), std::string::npos);
  EXPECT_NE(ErrorOf("[reward]\nposition = -1.0").find("reward.position"), std::string::npos);
  EXPECT_NE(ErrorOf("[action]\nmax_rate_radps = 4.0").find("control.rate.max_rate_radps"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[action]\nthrottle_range = 0.0").find("action.throttle_range"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start_tilt_rad = 2.0").find("start_tilt_rad"), std::string::npos);
  EXPECT_NE(ErrorOf("start_yaw_rad = 3.2").find("start_yaw_rad"), std::string::npos);
  EXPECT_NE(ErrorOf("[physics]\ncrash_speed_mps = 0.0").find("physics.crash_speed_mps"),
            std::string::npos);
  EXPECT_NE(ErrorOf("max_tick = 3").find("max_tick"), std::string::npos);
  // The resolved config round-trips.
  FlightConfig c;
  c.action.level = "motors";
  c.reward.alive = 0.25;
  const FlightConfig back =
      config::FromString<FlightConfig>(config::ToTomlString(c), "resolved.toml");
  EXPECT_EQ(back.action.level, "motors");
  EXPECT_EQ(back.reward.alive, 0.25);
  EXPECT_EQ(back.goal_max_m, c.goal_max_m);
}

TEST(FlightConfig, UnknownAirframeIsAnError) {
  FlightConfig c;
  c.airframe = "zeppelin";
  EXPECT_THROW(FlightEnv env(c), Error);
}

// ------------------------------------------------------------------------------ reset

TEST(FlightReset, StartsAndGoalsAreDrawnInsideTheirBoxes) {
  FlightConfig c;
  FlightEnv env(c);
  Obs o(env.spec());
  Rng rng(3, 0);
  double max_tilt = 0, max_rate = 0, max_v = 0;
  for (int i = 0; i < 200; ++i) {
    env.Reset(rng);
    const physics::QuadrotorState& x = env.world().state(0);
    for (int a = 0; a < 3; ++a) {
      ASSERT_GE(env.goal()[a], c.goal_min_m[a]);
      ASSERT_LE(env.goal()[a], c.goal_max_m[a]);
      ASSERT_GE(x.p_WB[a], c.start_min_m[a]);
      ASSERT_LE(x.p_WB[a], c.start_max_m[a]);
      max_v = std::max(max_v, std::abs(x.v_WB[a]));
      max_rate = std::max(max_rate, std::abs(x.w_WB_B[a]));
    }
    const Eigen::Vector3d rpy = math::EulerFromQuat(x.q_WB);
    max_tilt = std::max({max_tilt, std::abs(rpy.x()), std::abs(rpy.y())});
    EXPECT_FALSE(env.done());
    EXPECT_EQ(env.tick(), 0);
    env.WriteObservation(o.view);
    ExpectInBounds(env.spec(), o);
    EXPECT_EQ(o.data[kPrevAction], std::vector<float>(4, 0.f));
    EXPECT_NEAR((o.Vec(kGoalError) - (env.goal() - x.p_WB)).norm(), 0.0, 1e-6);
  }
  EXPECT_LE(max_v, c.start_speed_mps);
  EXPECT_GT(max_v, 0.8 * c.start_speed_mps);  // the ranges are really used
  EXPECT_LE(max_tilt, c.start_tilt_rad + 1e-9);
  EXPECT_GT(max_tilt, 0.8 * c.start_tilt_rad);
  EXPECT_LE(max_rate, c.start_rate_radps);
  EXPECT_GT(max_rate, 0.8 * c.start_rate_radps);
}

TEST(FlightReset, SameRngSameEpisode) {
  FlightEnv a{FlightConfig{}}, b{FlightConfig{}};
  Rng ra(9, 4), rb(9, 4);
  a.Reset(ra);
  b.Reset(rb);
  for (int t = 0; t < 100 && !a.done(); ++t) {
    const auto act = Act(0.1f * std::sin(t * 0.1f), 0.02f, -0.1f, 0.05f);
    a.Step(act);
    b.Step(act);
  }
  EXPECT_GT(a.tick(), 10);
  EXPECT_EQ(a.StateHash(), b.StateHash());
  Rng rc(10, 4);
  b.Reset(rc);
  EXPECT_NE(a.goal(), b.goal());
}

// ------------------------------------------------------------------------------ physics

TEST(FlightPhysics, ZeroRatesAtHoverThrustHoldAltitude) {
  // From rest at the goal, a = 0 on the rates level = zero body rates at the hover
  // throttle: the drone must stay put for 2 s, earning the alive bonus every tick.
  FlightConfig c;
  FlightEnv env(c);
  const Eigen::Vector3d goal(0.3, -0.2, 1.5);
  env.ResetTo(AtRest(env, goal, 0.4), goal);
  for (int t = 0; t < 100; ++t) {
    const StepOutcome o = env.Step(Act(0, 0, 0, 0));
    ASSERT_FALSE(o.terminated || o.truncated);
    EXPECT_NEAR(env.rewards()[0], c.reward.alive, 1e-6);
  }
  const physics::QuadrotorState& x = env.world().state(0);
  EXPECT_NEAR(x.p_WB.z(), goal.z(), 0.01);
  EXPECT_LT((x.p_WB - goal).norm(), 0.01);
  EXPECT_LT(x.v_WB.norm(), 0.01);
  EXPECT_NEAR(math::YawOf(x.q_WB), 0.4, 1e-3);
}

TEST(FlightPhysics, HoverActionHoldsOnEveryLevel) {
  for (const char* level : {"rates", "velocity", "motors"}) {
    FlightEnv env(WithLevel(level));
    const Eigen::Vector3d goal(0, 0, 2);
    env.ResetTo(AtRest(env, goal), goal);
    for (int t = 0; t < 100; ++t) env.Step(Act(0, 0, 0, 0));
    EXPECT_LT((env.world().state(0).p_WB - goal).norm(), 0.02) << level;
  }
}

TEST(FlightPhysics, FullDownThrottleCrashesIntoTheGround) {
  FlightConfig c;
  FlightEnv env(c);
  Obs o(env.spec());
  const Eigen::Vector3d start(0, 0, 1.0);
  env.ResetTo(AtRest(env, start), Eigen::Vector3d(0, 0, 1.5));
  StepOutcome out;
  int ticks = 0;
  while (!out.terminated && !out.truncated && ticks < 100) {
    out = env.Step(Act(0, 0, 0, -1));
    ++ticks;
  }
  ASSERT_TRUE(out.terminated) << "z = " << env.world().state(0).p_WB.z();
  EXPECT_FALSE(out.truncated);
  EXPECT_TRUE(out.loss);
  EXPECT_FALSE(out.win);
  EXPECT_EQ(env.crash(), CrashKind::kGround);
  EXPECT_LT(ticks, 40);  // ~0.55 s at 0.68 g down from 1 m
  EXPECT_LT(env.rewards()[0], c.reward.crash + 1e-3);
  EXPECT_GT(env.rewards()[0], c.reward.crash - 1.0);
  const EpisodeStats s = env.Episode();
  EXPECT_TRUE(s.loss);
  EXPECT_FALSE(s.win);
  EXPECT_EQ(s.length, ticks);
  EXPECT_EQ(s.extra[kCrashedStat], 1.0);
  EXPECT_EQ(s.extra[kSuccessStat], 0.0);
  EXPECT_NEAR(s.extra[kFinalDistanceStat], (env.goal() - env.world().state(0).p_WB).norm(), 1e-12);
  EXPECT_TRUE(env.done());
  env.WriteObservation(o.view);  // the crash step's observation is finite and in bounds
  ExpectInBounds(env.spec(), o);
  EXPECT_THROW(env.Step(Act(0, 0, 0, 0)), Error);
}

TEST(FlightPhysics, LeavingTheFlightVolumeIsABoundsCrash) {
  FlightConfig c = WithLevel("velocity");
  FlightEnv env(c);
  env.ResetTo(AtRest(env, {3.0, 0, 1.5}), Eigen::Vector3d(0, 0, 1.5));
  StepOutcome out;
  int ticks = 0;
  while (!out.terminated && ticks < 200) {
    out = env.Step(Act(1, 0, 0, 0));
    ++ticks;
  }
  ASSERT_TRUE(out.terminated);
  EXPECT_TRUE(out.loss);
  EXPECT_EQ(env.crash(), CrashKind::kBounds);
  EXPECT_GT(env.world().state(0).p_WB.x(), c.bounds_max_m[0]);
  EXPECT_LT(env.rewards()[0], c.reward.crash + 1e-3);
}

TEST(FlightPhysics, ANonFiniteStateTerminatesAndIsCounted) {
  // A physics blow-up guard tighter than the start rates makes the first substep invalid.
  FlightConfig c;
  c.physics.max_rate_radps = 1.0;
  FlightEnv env(c);
  Obs o(env.spec());
  physics::QuadrotorState s = AtRest(env, {0, 0, 1.5});
  s.w_WB_B = {2.0, 0, 0};
  env.ResetTo(s, Eigen::Vector3d(0, 0, 1.5));
  const StepOutcome out = env.Step(Act(0, 0, 0, 0));
  EXPECT_TRUE(out.terminated);
  EXPECT_TRUE(out.loss);
  EXPECT_EQ(env.crash(), CrashKind::kInvalid);
  EXPECT_EQ(env.invalid_states(), 1);
  EXPECT_TRUE(std::isfinite(env.rewards()[0]));
  EXPECT_EQ(env.Episode().extra[kCrashedStat], 1.0);
  env.WriteObservation(o.view);
  ExpectInBounds(env.spec(), o);
}

TEST(FlightEpisode, TimeOutTruncatesAtTheEpisodeLengthAndHoldingTheGoalWins) {
  FlightConfig c;
  FlightEnv env(c);
  const Eigen::Vector3d goal(0, 0, 1.5);
  env.ResetTo(AtRest(env, goal), goal);
  for (int t = 1; t <= c.max_ticks(); ++t) {
    const StepOutcome o = env.Step(Act(0, 0, 0, 0));
    ASSERT_FALSE(o.terminated) << t;
    ASSERT_EQ(o.truncated, t == c.max_ticks()) << t;
    ASSERT_EQ(o.win, t == c.max_ticks()) << t;
    ASSERT_FALSE(o.loss);
    EXPECT_EQ(env.success(), t >= c.success_tick()) << t;
  }
  EXPECT_TRUE(env.done());
  const EpisodeStats s = env.Episode();
  EXPECT_EQ(s.length, 300);
  EXPECT_TRUE(s.win);
  EXPECT_FALSE(s.loss);
  EXPECT_EQ(s.extra[kSuccessStat], 1.0);
  EXPECT_EQ(s.extra[kCrashedStat], 0.0);
  // The zero action is the sea-level hover signal; at 1.5 m the air is thinner by
  // 1 - rho(1.5 m)/rho(0) = 1.4e-4 (physics.air_density_altitude, AirSim's density ratio),
  // so it sinks at g (1 - sigma): 2.5 cm after the 6 s episode (below drag's 0.1 m/s cutoff).
  const double sink = 9.81 * (1 - c.physics.DensityRatioAt(goal.z()));
  const double t_ep = c.max_ticks() * c.physics.tick_s();
  EXPECT_NEAR(s.extra[kFinalDistanceStat], 0.5 * sink * t_ep * t_ep, 1e-3);
  EXPECT_NEAR(s.extra[kFinalSpeedStat], sink * t_ep, 1e-3);
  EXPECT_NEAR(s.team_reward, 300 * c.reward.alive, 1e-3);
  EXPECT_THROW(env.Step(Act(0, 0, 0, 0)), Error);
}

TEST(FlightEpisode, SuccessIsTakenAtTheMetricTickOnly) {
  FlightConfig c = WithLevel("velocity");
  const Eigen::Vector3d goal(0, 0, 1.5);
  {  // Hovering 0.3 m off the goal: no success, no win, yet a time-out (not a loss).
    FlightEnv env(c);
    env.ResetTo(AtRest(env, goal + Eigen::Vector3d(0.3, 0, 0)), goal);
    StepOutcome o;
    for (int t = 0; t < c.max_ticks(); ++t) o = env.Step(Act(0, 0, 0, 0));
    EXPECT_TRUE(o.truncated);
    EXPECT_FALSE(o.win);
    EXPECT_FALSE(o.loss);
    EXPECT_EQ(env.Episode().extra[kSuccessStat], 0.0);
    EXPECT_NEAR(env.Episode().extra[kFinalDistanceStat], 0.3, 0.02);
  }
  {  // At the goal at the metric tick, then flying off: success stays, final distance grows.
    FlightEnv env(c);
    env.ResetTo(AtRest(env, goal), goal);
    StepOutcome o;
    for (int t = 1; t <= c.max_ticks(); ++t)
      o = env.Step(t <= c.success_tick() ? Act(0, 0, 0, 0) : Act(0.5, 0, 0, 0));
    EXPECT_TRUE(o.win);
    EXPECT_EQ(env.Episode().extra[kSuccessStat], 1.0);
    EXPECT_GT(env.Episode().extra[kFinalDistanceStat], 0.3);
    EXPECT_GT(env.Episode().extra[kFinalSpeedStat], 0.5);
  }
  {  // Moving through the goal at the metric tick is not a success (speed criterion).
    FlightEnv env(c);
    env.ResetTo(AtRest(env, goal), goal);
    for (int t = 1; t <= c.success_tick(); ++t)
      env.Step(t > c.success_tick() - 10 ? Act(1, 0, 0, 0) : Act(0, 0, 0, 0));
    const physics::QuadrotorState& x = env.world().state(0);
    ASSERT_LT((x.p_WB - goal).norm(), c.success_distance_m);
    ASSERT_GT(x.v_WB.norm(), c.success_speed_mps);
    EXPECT_FALSE(env.success());
  }
}

// ------------------------------------------------------------------------------ reward

TEST(FlightReward, CloserAndSlowerIsBetterAndTheGoalAtRestPaysTheAliveBonus) {
  FlightConfig c;
  FlightEnv env(c);
  const Eigen::Vector3d goal(0, 0, 1.5);
  auto first_reward = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
    physics::QuadrotorState s = AtRest(env, p);
    s.v_WB = v;
    env.ResetTo(s, goal);
    env.Step(Act(0, 0, 0, 0));
    return env.rewards()[0];
  };
  const float at_goal = first_reward(goal, Eigen::Vector3d::Zero());
  const float near = first_reward(goal + Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d::Zero());
  const float far = first_reward(goal + Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d::Zero());
  const float moving = first_reward(goal, Eigen::Vector3d(0, 1.0, 0));
  EXPECT_NEAR(at_goal, c.reward.alive, 1e-6);
  EXPECT_GT(at_goal, near);
  EXPECT_GT(near, far);
  EXPECT_GT(at_goal, moving);
  // The documented formula: r = alive - dt * w_p * |e|^2 at rest with a = 0.
  EXPECT_NEAR(far, c.reward.alive - c.tick_s() * c.reward.position * 1.5 * 1.5, 1e-4);
  // The action costs: a hover-neutral but large action pays w_a * |a|^2 * dt more.
  env.ResetTo(AtRest(env, goal), goal);
  env.Step(Act(0, 0, 0.5, 0));
  EXPECT_LT(env.rewards()[0], at_goal - 0.9 * c.tick_s() * c.reward.action * 0.25);
}

// reward.position_abs adds dt * w_e * |e|: near the goal it outweighs the flat |e|^2 term.
TEST(FlightReward, LinearPositionTermPullsAllTheWayToTheGoal) {
  FlightConfig c;
  c.reward.position_abs = 2.0;
  FlightEnv env(c);
  const Eigen::Vector3d goal(0, 0, 1.5);
  env.ResetTo(AtRest(env, goal + Eigen::Vector3d(0, 0.05, 0)), goal);
  env.Step(Act(0, 0, 0, 0));
  const double e = (env.world().state(0).p_WB - goal).norm();
  EXPECT_NEAR(env.rewards()[0],
              c.reward.alive - c.tick_s() * (c.reward.position * e * e + 2.0 * e +
                                             c.reward.velocity *
                                                 env.world().state(0).v_WB.squaredNorm() +
                                             c.reward.body_rate *
                                                 env.world().state(0).w_WB_B.squaredNorm()),
              1e-5);
  EXPECT_GT(2.0 * e, c.reward.position * e * e * 10) << "the linear term dominates at 5 cm";
  c.reward.position_abs = -1;
  EXPECT_THROW(c.Validate(), Error);
}

// ------------------------------------------------------------------------------ actions

// Runs `ticks` steps of `a` from rest at p (heading yaw), then returns the state.
physics::QuadrotorState Fly(FlightEnv& env, double yaw, const std::vector<float>& a, int ticks,
                            int coast_ticks = 0) {
  const Eigen::Vector3d p(0, 0, 2.0);
  env.ResetTo(AtRest(env, p, yaw), p);
  for (int t = 0; t < ticks; ++t) env.Step(a);
  for (int t = 0; t < coast_ticks; ++t) env.Step(Act(0, 0, 0, 0));
  return env.world().state(0);
}

TEST(FlightActions, RatesLevelFollowsTheFrameConventions) {
  FlightEnv env(WithLevel("rates"));
  // Positive pitch rate = nose down (frames.md) -> thrust tilts forward -> +x_B. 0.1 · 2.5
  // rad/s for 10 ticks = 0.05 rad of pitch, then zero rates hold it.
  physics::QuadrotorState x = Fly(env, 0.0, Act(0, 0.1f, 0, 0), 10, 25);
  EXPECT_GT(math::EulerFromQuat(x.q_WB).y(), 0.03);
  EXPECT_GT(x.v_WB.x(), 0.2);
  EXPECT_LT(std::abs(x.v_WB.y()), 0.05);
  // Heading north (yaw = π/2): forward is +y world.
  x = Fly(env, std::numbers::pi / 2, Act(0, 0.1f, 0, 0), 10, 25);
  EXPECT_GT(x.v_WB.y(), 0.2);
  EXPECT_LT(std::abs(x.v_WB.x()), 0.05);
  // Positive roll rate = right side down -> thrust tilts right -> −y_B.
  x = Fly(env, 0.0, Act(0.1f, 0, 0, 0), 10, 25);
  EXPECT_LT(x.v_WB.y(), -0.2);
  // Positive yaw rate = CCW seen from above.
  x = Fly(env, 0.0, Act(0, 0, 0.2f, 0), 25);  // 0.5 rad/s for 0.5 s, minus the loop's lag
  EXPECT_GT(math::YawOf(x.q_WB), 0.1);
  EXPECT_LT(math::YawOf(x.q_WB), 0.26);
  // Throttle above hover climbs, below descends.
  EXPECT_GT(Fly(env, 0.0, Act(0, 0, 0, 0.2f), 25).v_WB.z(), 0.3);
  EXPECT_LT(Fly(env, 0.0, Act(0, 0, 0, -0.2f), 25).v_WB.z(), -0.3);
}

TEST(FlightActions, VelocityLevelTracksTheWorldVelocity) {
  FlightConfig c = WithLevel("velocity");
  FlightEnv env(c);
  // Heading 1 rad: the set-point is in the world frame, independent of the heading.
  physics::QuadrotorState x = Fly(env, 1.0, Act(0.5f, 0, 0, 0), 100);
  EXPECT_NEAR(x.v_WB.x(), 0.5 * c.action.max_speed_mps, 0.1);
  EXPECT_NEAR(x.v_WB.y(), 0.0, 0.1);
  EXPECT_GT(x.p_WB.x(), 1.0);
  x = Fly(env, 0.0, Act(0, -0.5f, 0, 0), 100);
  EXPECT_NEAR(x.v_WB.y(), -0.5 * c.action.max_speed_mps, 0.1);
  x = Fly(env, 0.0, Act(0, 0, 0.25f, 0), 100);
  EXPECT_NEAR(x.v_WB.z(), 0.25 * c.action.max_speed_mps, 0.05);
  x = Fly(env, 0.0, Act(0, 0, 0, 0.5f), 50);  // yaw rate 0.5 rad/s for 1 s, minus the lag
  EXPECT_GT(math::YawOf(x.q_WB), 0.3);
  EXPECT_LT(math::YawOf(x.q_WB), 0.52);
}

TEST(FlightActions, MotorsLevelFollowsTheRotorOrder) {
  FlightEnv env(WithLevel("motors"));
  // Rear rotors (1 RL, 3 RR) faster -> nose down -> positive pitch, forward (+x) motion.
  physics::QuadrotorState x = Fly(env, 0.0, Act(-0.01f, 0.01f, -0.01f, 0.01f), 10);
  EXPECT_GT(x.w_WB_B.y(), 0.1);
  EXPECT_GT(math::EulerFromQuat(x.q_WB).y(), 0.0);
  x = Fly(env, 0.0, Act(-0.01f, 0.01f, -0.01f, 0.01f), 10, 10);
  EXPECT_GT(x.v_WB.x(), 0.0);
  // Left rotors (1 RL, 2 FL) faster -> right side down -> positive roll rate.
  x = Fly(env, 0.0, Act(-0.01f, 0.01f, 0.01f, -0.01f), 10);
  EXPECT_GT(x.w_WB_B.x(), 0.1);
  // CW rotors (2, 3) faster -> yaw left (+z).
  x = Fly(env, 0.0, Act(-0.2f, -0.2f, 0.2f, 0.2f), 10);
  EXPECT_GT(x.w_WB_B.z(), 0.1);
  // All up climbs.
  EXPECT_GT(Fly(env, 0.0, Act(0.2f, 0.2f, 0.2f, 0.2f), 25).v_WB.z(), 0.3);
}

TEST(FlightActions, OutOfRangeIsClippedAndNonFiniteIsZeroAndCounted) {
  for (const char* level : {"rates", "velocity", "motors"}) {
    FlightEnv a(WithLevel(level)), b(WithLevel(level));
    Obs o(a.spec());
    Rng ra(1, 1), rb(1, 1);
    a.Reset(ra);
    b.Reset(rb);
    const float inf = std::numeric_limits<float>::infinity();
    a.Step(Act(NAN, 3.0f, -inf, -7.0f));
    b.Step(Act(0, 1, 0, -1));
    EXPECT_EQ(a.StateHash(), b.StateHash()) << level;
    EXPECT_EQ(a.sanitized_actions(), 1) << level;
    EXPECT_EQ(b.sanitized_actions(), 0) << level;
    EXPECT_EQ(a.rewards()[0], b.rewards()[0]) << level;
    a.WriteObservation(o.view);
    EXPECT_EQ(o.data[kPrevAction], (std::vector<float>{0, 1, 0, -1})) << level;
    a.Step(Act(0, 0, 0, 0));
    EXPECT_EQ(a.sanitized_actions(), 1) << level;
  }
}

TEST(FlightEnv, WriteObservationRefusesAWrongView) {
  FlightEnv env{FlightConfig{}};
  Rng rng(1, 0);
  env.Reset(rng);
  Obs o(env.spec());
  ObsView bad = o.view;
  bad.num_fields = 4;
  EXPECT_THROW(env.WriteObservation(bad), Error);
  bad = o.view;
  bad.field[kRotation] = bad.field[kRotation].subspan(0, 4);
  EXPECT_THROW(env.WriteObservation(bad), Error);
  EXPECT_THROW(env.Step(std::vector<float>{0, 0, 0}), Error);
}

TEST(FlightEnv, ObservationMatchesTheState) {
  FlightEnv env{FlightConfig{}};
  Rng rng(5, 0);
  env.Reset(rng);
  env.Step(Act(0.3f, -0.2f, 0.1f, 0.1f));
  Obs o(env.spec());
  env.WriteObservation(o.view);
  const physics::QuadrotorState& x = env.world().state(0);
  EXPECT_NEAR((o.Vec(kGoalError) - (env.goal() - x.p_WB)).norm(), 0, 1e-6);
  EXPECT_NEAR((o.Vec(kVelocity) - x.v_WB).norm(), 0, 1e-6);
  EXPECT_NEAR((o.Vec(kBodyRates) - x.w_WB_B).norm(), 0, 1e-6);
  const Eigen::Matrix3d R = x.q_WB.toRotationMatrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(o.data[kRotation][3 * i + j], R(i, j), 1e-6);
  // Column 2 = body z (thrust axis) in the world.
  const Eigen::Vector3d z_B = x.q_WB * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(o.data[kRotation][2], z_B.x(), 1e-6);
  EXPECT_NEAR(o.data[kRotation][5], z_B.y(), 1e-6);
  EXPECT_NEAR(o.data[kRotation][8], z_B.z(), 1e-6);
  EXPECT_EQ(o.data[kPrevAction], (std::vector<float>{0.3f, -0.2f, 0.1f, 0.1f}));
}

TEST(FlightEnv, StepResetAndWriteObservationAllocateNothing) {
  for (const char* level : {"rates", "velocity", "motors"}) {
    FlightEnv env(WithLevel(level));
    Obs o(env.spec());
    Rng rng(2, 0);
    env.Reset(rng);
    const std::vector<float> a = Act(0.2f, -0.1f, 0.05f, 0.3f);
    const std::vector<float> nan = Act(NAN, 0, 0, 0);
    const int64_t before = counterswarm::testing::AllocationCount();
    for (int t = 0; t < 600; ++t) {
      if (env.done()) env.Reset(rng);
      env.Step(t % 7 == 0 ? nan : a);
      env.WriteObservation(o.view);
      (void)env.Episode();
      (void)env.StateHash();
    }
    EXPECT_EQ(counterswarm::testing::AllocationCount() - before, 0) << level;
  }
  // The counter does count: building an env allocates.
  const int64_t before = counterswarm::testing::AllocationCount();
  { FlightEnv tmp{FlightConfig{}}; }
  EXPECT_GT(counterswarm::testing::AllocationCount() - before, 10);
}

// ------------------------------------------------------------------------------ feasibility

// Scripted controllers acting only through the env interface (observation in, action out).
// Velocity level: a P controller on the goal error (the cascade's velocity loop damps).
std::vector<float> VelocityController(const Obs& o, const FlightConfig& c) {
  // (m/s) per m. With the cascade's velocity loop (~0.5 s) a gain of 2 rings (ζ ≈ 0.5) and
  // misses the speed criterion in half the episodes; 0.6-1.5 all succeed.
  const double kp = 1.0;
  std::vector<float> a(4, 0.f);
  for (int k = 0; k < 3; ++k)
    a[k] = static_cast<float>(std::clamp(kp * o.data[kGoalError][k] / c.action.max_speed_mps,
                                         -1.0, 1.0));
  return a;
}

// Rates level: PD on position -> desired acceleration -> thrust direction and magnitude ->
// body rates proportional to the tilt error, zero yaw rate, throttle from the hover signal.
std::vector<float> RatesController(const Obs& o, const FlightConfig& c, double hover) {
  const double kp = 4.0, kd = 3.0, k_att = 8.0, g = 9.81, max_tilt = 0.6;
  const Eigen::Vector3d e = o.Vec(kGoalError), v = o.Vec(kVelocity);
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = o.data[kRotation][3 * i + j];
  Eigen::Vector3d acc = kp * e - kd * v;
  const double h = acc.head<2>().norm(), h_max = g * std::tan(max_tilt);
  if (h > h_max) acc.head<2>() *= h_max / h;
  acc.z() = std::clamp(acc.z(), -0.5 * g, 0.5 * g);
  const Eigen::Vector3d f = acc + Eigen::Vector3d(0, 0, g);  // specific thrust wanted
  const Eigen::Vector3d z_b = R.col(2), z_d = f.normalized();
  const Eigen::Vector3d w_B = R.transpose() * (k_att * z_b.cross(z_d));
  const double throttle = hover * f.dot(z_b) / g;
  std::vector<float> a(4);
  a[0] = static_cast<float>(std::clamp(w_B.x() / c.action.max_rate_radps, -1.0, 1.0));
  a[1] = static_cast<float>(std::clamp(w_B.y() / c.action.max_rate_radps, -1.0, 1.0));
  a[2] = 0.f;
  a[3] = static_cast<float>(std::clamp((throttle - hover) / c.action.throttle_range, -1.0, 1.0));
  return a;
}

template <class Controller>
int Successes(const FlightConfig& c, int episodes, Controller controller) {
  FlightEnv env(c);
  Obs o(env.spec());
  int wins = 0;
  for (int e = 0; e < episodes; ++e) {
    Rng rng(2024, static_cast<uint64_t>(e));
    env.Reset(rng);
    StepOutcome out;
    while (!out.terminated && !out.truncated) {
      env.WriteObservation(o.view);
      out = env.Step(controller(o, env));
    }
    const EpisodeStats s = env.Episode();
    EXPECT_EQ(s.win, s.extra[kSuccessStat] == 1.0);
    wins += s.win ? 1 : 0;
    if (!s.win)
      std::printf("episode %d: len %d crashed %g final distance %.3f m speed %.3f m/s\n", e,
                  s.length, s.extra[kCrashedStat], s.extra[kFinalDistanceStat],
                  s.extra[kFinalSpeedStat]);
  }
  return wins;
}

TEST(FlightFeasibility, APControllerOnTheVelocityLevelReachesAndHoldsTheGoal) {
  const FlightConfig c = WithLevel("velocity");
  const int wins =
      Successes(c, 50, [&](const Obs& o, const FlightEnv&) { return VelocityController(o, c); });
  EXPECT_GE(wins, 48) << wins << " / 50";  // >= 95 %
  std::printf("velocity-level P controller: %d / 50 successes\n", wins);
}

TEST(FlightFeasibility, APDControllerOnTheRatesLevelReachesAndHoldsTheGoal) {
  const FlightConfig c;  // rates level (default)
  const int wins = Successes(c, 50, [&](const Obs& o, const FlightEnv& env) {
    return RatesController(o, c, env.hover_signal());
  });
  EXPECT_GE(wins, 48) << wins << " / 50";
  std::printf("rates-level PD controller: %d / 50 successes\n", wins);
}


// ------------------------------------------------------------------------------ sensors

FlightConfig Noisy(bool noise = true) {
  FlightConfig c;
  c.observation.sensors = "noisy";
  c.sensors.noise = noise;
  return c;
}

TEST(FlightSensors, ConfigKeysAndErrors) {
  EXPECT_EQ(FlightConfig{}.observation.sensors, "truth");
  EXPECT_TRUE(FlightConfig{}.sensors.imu.enabled);
  EXPECT_TRUE(FlightConfig{}.sensors.gps.enabled);
  EXPECT_NE(ErrorOf("[observation]\nsensors = \"perfect\"").find("observation.sensors"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[sensors.gps]\nupdate_frequency = 0.0").find("sensors.gps.update_frequency"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[sensors.imu]\narw = 1.0").find("sensors.imu.arw"), std::string::npos);
  EXPECT_EQ(ErrorOf("[observation]\nsensors = \"noisy\"\n[sensors.gps]\nupdate_latency = 0.1"), "");
  FlightConfig c = Noisy();
  c.sensors.gps.velocity_noise_sigma = 0.2;
  const FlightConfig back = config::FromString<FlightConfig>(config::ToTomlString(c), "resolved.toml");
  EXPECT_EQ(back.observation.sensors, "noisy");
  EXPECT_EQ(back.sensors.gps.velocity_noise_sigma, 0.2);
  EXPECT_NE(MakeEnvSpec(c).description.find("noisy on-board sensors"), std::string::npos);
  EXPECT_NE(MakeEnvSpec(c).obs[kBodyRates].description.find("IMU gyro"), std::string::npos);
}

TEST(FlightSensors, NoisyWithNoiseOffIsTheTruthBitForBit) {
  FlightEnv truth{FlightConfig{}}, ideal{Noisy(/*noise=*/false)};
  Rng r1(8, 0), r2(8, 0);
  truth.Reset(r1);
  ideal.Reset(r2);
  Obs a(truth.spec()), b(ideal.spec());
  for (int t = 0; t < 200 && !truth.done(); ++t) {
    const std::vector<float> act = Act(0.2f * std::sin(0.1f * t), 0.1f, -0.1f, 0.05f);
    truth.Step(act);
    ideal.Step(act);
    truth.WriteObservation(a.view);
    ideal.WriteObservation(b.view);
    ASSERT_EQ(a.data, b.data) << "tick " << t;
  }
}

TEST(FlightSensors, NoisyObservationCarriesTheSensorNoise) {
  const FlightConfig c = Noisy();
  FlightEnv env(c);
  Rng rng(3, 0);
  env.Reset(rng);
  Obs o(env.spec());
  std::vector<double> dw, dp;
  for (int t = 0; t < 250 && !env.done(); ++t) {
    env.Step(Act(0, 0, 0, 0));
    env.WriteObservation(o.view);
    ExpectInBounds(env.spec(), o);
    const physics::QuadrotorState& x = env.world().state(0);
    dw.push_back(o.data[kBodyRates][0] - x.w_WB_B.x());
    dp.push_back(o.data[kGoalError][0] - (env.goal() - x.p_WB).x());
    // The sensors read what the world's API returns.
    EXPECT_EQ(o.data[kBodyRates][1], static_cast<float>(env.world().ReadImu(0).angular_velocity_B.y()));
  }
  ASSERT_GT(dw.size(), 100u);
  auto rms = [](const std::vector<double>& xs) {
    double s = 0;
    for (double x : xs) s += x * x;
    return std::sqrt(s / static_cast<double>(xs.size()));
  };
  const double gyro_sigma = c.sensors.imu.gyro_arw_si() / std::sqrt(c.tick_s());
  EXPECT_NEAR(rms(dw), gyro_sigma, 0.2 * gyro_sigma);
  // GPS: 0.1 m white noise plus 0.2 s of latency on a slowly moving drone.
  EXPECT_GT(rms(dp), 0.05);
  EXPECT_LT(rms(dp), 0.5);
}

TEST(FlightSensors, SameRngSameNoisyEpisodeOtherRngOther) {
  FlightEnv a(Noisy()), b(Noisy());
  Rng r1(4, 0), r2(4, 0);
  a.Reset(r1);
  b.Reset(r2);
  for (int t = 0; t < 50; ++t) {
    a.Step(Act(0.1f, 0, 0, 0));
    b.Step(Act(0.1f, 0, 0, 0));
  }
  EXPECT_EQ(a.StateHash(), b.StateHash());
  // Same start (ResetTo) but another sensor seed through Reset: other readings.
  FlightEnv c(Noisy()), d(Noisy());
  Rng r3(4, 0), r4(4, 0);
  c.Reset(r3);
  d.Reset(r4);
  const physics::QuadrotorState s0 = c.world().state(0);
  c.ResetTo(s0, c.goal());
  d.ResetTo(s0, c.goal());
  EXPECT_EQ(c.world().ReadGps(0).p_W, d.world().ReadGps(0).p_W) << "ResetTo uses a fixed seed";
  Rng r5(4, 1);
  d.Reset(r5);
  d.ResetTo(s0, c.goal());
  EXPECT_EQ(c.StateHash(), d.StateHash()) << "ResetTo depends on its arguments only";
}

TEST(FlightSensors, NoisyStepResetAndWriteObservationAllocateNothing) {
  FlightEnv env(Noisy());
  Obs o(env.spec());
  Rng rng(2, 0);
  env.Reset(rng);
  const std::vector<float> a = Act(0.2f, -0.1f, 0.05f, 0.3f);
  const int64_t before = counterswarm::testing::AllocationCount();
  for (int t = 0; t < 700; ++t) {
    if (env.done()) env.Reset(rng);
    env.Step(a);
    env.WriteObservation(o.view);
    (void)env.StateHash();
  }
  EXPECT_EQ(counterswarm::testing::AllocationCount() - before, 0);
}

TEST(FlightSensors, VelocityControllerOnNoisyObservationsStaysNearTheGoal) {
  FlightConfig c = Noisy();
  c.action.level = "velocity";
  FlightEnv env(c);
  Obs o(env.spec());
  for (int e = 0; e < 10; ++e) {
    Rng rng(2024, static_cast<uint64_t>(e));
    env.Reset(rng);
    StepOutcome out;
    while (!out.terminated && !out.truncated) {
      env.WriteObservation(o.view);
      out = env.Step(VelocityController(o, c));
    }
    const EpisodeStats s = env.Episode();
    EXPECT_EQ(s.extra[kCrashedStat], 0.0) << "episode " << e;
    EXPECT_LT(s.extra[kFinalDistanceStat], 0.2) << "episode " << e;  // truth: ~0.001 m
  }
}

}  // namespace
}  // namespace counterswarm::env::flight
