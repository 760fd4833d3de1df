#include "counterswarm/env/perimeter/perimeter_arena.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace counterswarm::env::perimeter {
namespace {

constexpr float kTick = -0.005f;

PerimeterConfig Small(int d, int a) {
  PerimeterConfig c;
  c.num_defenders = d;
  c.num_attackers = a;
  return c;
}

// An arena with every agent parked far apart: defenders at (−50, 10 i), attackers at
// (60, 10 j) heading in at 0.1 m/tick. Nothing happens until a test moves someone.
struct Scripted {
  explicit Scripted(const PerimeterConfig& c) : arena(c), zeros(2 * c.num_defenders, 0.f) {
    Rng rng(1);
    arena.Reset(rng);
    for (int i = 0; i < c.num_defenders; ++i) arena.SetDefender(i, -50.f, 10.f * i);
    for (int j = 0; j < c.num_attackers; ++j) arena.SetAttacker(j, 60.f, 10.f * j);
  }
  StepResult Step() { return arena.Step(zeros); }
  PerimeterArena arena;
  std::vector<float> zeros;
};

TEST(PerimeterArena, TickPenaltyToEveryDefender) {
  Scripted s(Small(3, 2));
  const StepResult r = s.Step();
  EXPECT_FALSE(r.terminated || r.truncated);
  EXPECT_EQ(r.interdictions, 0);
  for (float x : s.arena.rewards()) EXPECT_FLOAT_EQ(x, kTick);
  EXPECT_NEAR(s.arena.episode_team_reward(), 3 * kTick, 1e-7);
  EXPECT_EQ(s.arena.tick(), 1);
}

TEST(PerimeterArena, StraightAttackersFlyAtMaxSpeedToTheCentre) {
  Scripted s(Small(1, 1));
  s.arena.SetAttacker(0, 30.f, 40.f);  // 50 m out
  EXPECT_NEAR(s.arena.attacker_vx()[0], -0.6f, 1e-6);
  EXPECT_NEAR(s.arena.attacker_vy()[0], -0.8f, 1e-6);
  for (int k = 0; k < 10; ++k) s.Step();
  EXPECT_NEAR(std::hypot(s.arena.attacker_x()[0], s.arena.attacker_y()[0]), 49.0, 1e-4);
  EXPECT_NEAR(s.arena.attacker_y()[0] / s.arena.attacker_x()[0], 4.0 / 3.0, 1e-5);
}

TEST(PerimeterArena, InterdictionCreditsTheResponsibleDefender) {
  Scripted s(Small(3, 2));
  s.arena.SetDefender(1, 10.f, 0.f);
  s.arena.SetAttacker(0, 10.4f, 0.f);  // moves to 10.3 first: 0.3 m from defender 1
  const StepResult r = s.Step();
  EXPECT_EQ(r.interdictions, 1);
  ASSERT_EQ(s.arena.interdictions().size(), 1u);
  EXPECT_EQ(s.arena.interdictions()[0].defender, 1);
  EXPECT_EQ(s.arena.interdictions()[0].attacker, 0);
  EXPECT_FLOAT_EQ(s.arena.rewards()[0], kTick);
  EXPECT_FLOAT_EQ(s.arena.rewards()[1], 5.f + kTick);
  EXPECT_FLOAT_EQ(s.arena.rewards()[2], kTick);
  EXPECT_EQ(s.arena.attacker_alive()[0], 0);
  EXPECT_EQ(s.arena.num_alive_attackers(), 1);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(s.arena.episode_interdictions(), 1);
}

TEST(PerimeterArena, JustOutsideTheRadiusIsNoInterdiction) {
  Scripted s(Small(1, 2));
  s.arena.SetDefender(0, 10.f, 0.f);
  s.arena.SetAttacker(0, 10.f, 0.61f);  // moves 0.1 m towards the origin: stays > 0.5 m away
  EXPECT_EQ(s.Step().interdictions, 0);
}

TEST(PerimeterArena, ContestedAttackerGoesToTheClosestDefender) {
  Scripted s(Small(3, 2));
  s.arena.SetAttacker(0, 10.1f, 0.f);  // at (10, 0) after its move
  s.arena.SetDefender(0, 10.f, 0.4f);
  s.arena.SetDefender(2, 10.f, -0.2f);  // closer
  s.Step();
  ASSERT_EQ(s.arena.interdictions().size(), 1u);
  EXPECT_EQ(s.arena.interdictions()[0].defender, 2);
  EXPECT_FLOAT_EQ(s.arena.rewards()[2], 5.f + kTick);
  EXPECT_FLOAT_EQ(s.arena.rewards()[0], kTick);
}

TEST(PerimeterArena, ExactTieGoesToTheLowerDefenderIndex) {
  Scripted s(Small(3, 2));
  s.arena.SetAttacker(0, 10.1f, 0.f);
  s.arena.SetDefender(2, 10.f, 0.25f);
  s.arena.SetDefender(1, 10.f, -0.25f);
  s.Step();
  ASSERT_EQ(s.arena.interdictions().size(), 1u);
  EXPECT_EQ(s.arena.interdictions()[0].defender, 1);
}

TEST(PerimeterArena, OneAttackerPerDefenderPerTick) {
  Scripted s(Small(1, 3));
  s.arena.SetDefender(0, 10.f, 0.f);
  s.arena.SetAttacker(0, 10.1f, 0.3f);   // both within the radius after moving
  s.arena.SetAttacker(1, 10.1f, -0.1f);  // closer
  StepResult r = s.Step();
  EXPECT_EQ(r.interdictions, 1);
  EXPECT_EQ(s.arena.interdictions()[0].attacker, 1);
  EXPECT_EQ(s.arena.attacker_alive()[0], 1);
  EXPECT_FLOAT_EQ(s.arena.rewards()[0], 5.f + kTick);
  // The other one falls the next tick (still within reach).
  r = s.Step();
  EXPECT_EQ(r.interdictions, 1);
  EXPECT_EQ(s.arena.interdictions()[0].attacker, 0);
}

TEST(PerimeterArena, TwoDefendersTwoAttackersBothFall) {
  // Closest pair first: defender 0 is closest to both attackers and takes attacker 1 (the
  // closer); defender 1 then takes attacker 0 — both fall in one tick.
  Scripted s(Small(2, 3));
  s.arena.SetAttacker(0, 10.1f, 0.f);   // (10, 0) after moving
  s.arena.SetAttacker(1, 10.1f, 0.3f);  // ≈ (10.0, 0.297)
  s.arena.SetDefender(0, 10.f, 0.15f);
  s.arena.SetDefender(1, 10.3f, 0.3f);
  EXPECT_EQ(s.Step().interdictions, 2);
  EXPECT_FLOAT_EQ(s.arena.rewards()[0], 5.f + kTick);
  EXPECT_FLOAT_EQ(s.arena.rewards()[1], 5.f + kTick);
  std::vector<std::pair<int, int>> got;
  for (auto x : s.arena.interdictions()) got.push_back({x.defender, x.attacker});
  EXPECT_EQ(got, (std::vector<std::pair<int, int>>{{0, 1}, {1, 0}}));
}

TEST(PerimeterArena, WinWhenTheLastAttackerFalls) {
  Scripted s(Small(2, 1));
  s.arena.SetDefender(0, 10.f, 0.f);
  s.arena.SetAttacker(0, 10.2f, 0.f);
  const StepResult r = s.Step();
  EXPECT_TRUE(r.win && r.terminated);
  EXPECT_FALSE(r.loss || r.truncated);
  EXPECT_FLOAT_EQ(s.arena.rewards()[0], 5.f + kTick + 100.f);
  EXPECT_FLOAT_EQ(s.arena.rewards()[1], kTick + 100.f);
  EXPECT_NEAR(s.arena.episode_team_reward(), 205.f + 2 * kTick, 1e-4);
  EXPECT_TRUE(s.arena.done());
}

TEST(PerimeterArena, LossWhenAnAttackerEntersTheRegion) {
  Scripted s(Small(2, 2));
  const float R = static_cast<float>(s.arena.config().region_radius_m);
  s.arena.SetAttacker(1, 0.f, R + 0.05f);  // at R − 0.05 after moving
  const StepResult r = s.Step();
  EXPECT_TRUE(r.loss && r.terminated);
  EXPECT_FALSE(r.win || r.truncated);
  for (float x : s.arena.rewards()) EXPECT_FLOAT_EQ(x, kTick - 100.f);
}

TEST(PerimeterArena, NotYetInTheRegionIsNoLoss) {
  Scripted s(Small(1, 1));
  const float R = static_cast<float>(s.arena.config().region_radius_m);
  s.arena.SetAttacker(0, R + 0.15f, 0.f);  // R + 0.05 after moving
  EXPECT_FALSE(s.Step().terminated);
  EXPECT_TRUE(s.Step().loss);  // next tick it is in
}

TEST(PerimeterArena, InterdictionAtTheEdgePreventsTheLoss) {
  Scripted s(Small(1, 2));
  const float R = static_cast<float>(s.arena.config().region_radius_m);
  s.arena.SetAttacker(0, R + 0.05f, 0.f);  // would be inside after its move
  s.arena.SetDefender(0, R, 0.f);
  const StepResult r = s.Step();
  EXPECT_EQ(r.interdictions, 1);
  EXPECT_FALSE(r.loss);
}

TEST(PerimeterArena, LossBeatsWinWhenBothCouldApply) {
  // The last two attackers: one interdicted, one breaching in the same tick → a loss.
  Scripted s(Small(1, 2));
  const float R = static_cast<float>(s.arena.config().region_radius_m);
  s.arena.SetDefender(0, 10.f, 0.f);
  s.arena.SetAttacker(0, 10.1f, 0.f);
  s.arena.SetAttacker(1, -R - 0.05f, 0.f);
  const StepResult r = s.Step();
  EXPECT_TRUE(r.loss);
  EXPECT_FALSE(r.win);
}

TEST(PerimeterArena, ScaledRegionDecidesTheLoss) {
  PerimeterConfig c = Small(40, 2);
  c.region_reference_defenders = 10;  // region 3 · sqrt(4) = 6 m
  Scripted s(c);
  s.arena.SetAttacker(0, 6.05f, 0.f);  // at 5.95 m after moving: inside the 6 m region
  EXPECT_TRUE(s.Step().loss);
}

TEST(PerimeterArena, TimeLimitTruncates) {
  PerimeterConfig c = Small(2, 2);
  c.max_ticks = 3;
  Scripted s(c);
  EXPECT_FALSE(s.Step().truncated);
  EXPECT_FALSE(s.Step().truncated);
  const StepResult r = s.Step();
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated || r.win || r.loss);
  for (float x : s.arena.rewards()) EXPECT_FLOAT_EQ(x, kTick);  // no terminal reward
  EXPECT_TRUE(s.arena.done());
}

TEST(PerimeterArena, ActionsAreClippedToMaxSpeed) {
  Scripted s(Small(3, 1));
  const float step = static_cast<float>(s.arena.config().StepLength());
  std::vector<float> a = {3.f, 4.f, 0.5f, 0.f, -0.6f, 0.8f};
  s.arena.Step(a);
  EXPECT_NEAR(s.arena.defender_x()[0], -50.f + 0.6f * step, 1e-5);
  EXPECT_NEAR(s.arena.defender_y()[0], 0.8f * step, 1e-5);
  EXPECT_NEAR(s.arena.defender_x()[1], -50.f + 0.5f * step, 1e-5);
  EXPECT_NEAR(s.arena.defender_x()[2], -50.f - 0.6f * step, 1e-5);
  EXPECT_NEAR(s.arena.defender_y()[2], 20.f + 0.8f * step, 1e-5);
}

TEST(PerimeterArena, HugeFiniteActionsKeepTheirDirection) {
  Scripted s(Small(1, 1));
  const float step = static_cast<float>(s.arena.config().StepLength());
  std::vector<float> a = {3e30f, -4e30f};
  s.arena.Step(a);
  EXPECT_NEAR(s.arena.defender_x()[0], -50.f + 0.6f * step, 1e-5);
  EXPECT_NEAR(s.arena.defender_y()[0], -0.8f * step, 1e-5);
  EXPECT_EQ(s.arena.sanitized_actions(), 0);
}

TEST(PerimeterArena, NonFiniteActionsAreZeroAndCounted) {
  Scripted s(Small(3, 1));
  std::vector<float> a = {NAN, 1.f, 1.f, INFINITY, 1.f, 0.f};
  s.arena.Step(a);
  EXPECT_EQ(s.arena.sanitized_actions(), 2);
  EXPECT_FLOAT_EQ(s.arena.defender_x()[0], -50.f);
  EXPECT_FLOAT_EQ(s.arena.defender_y()[0], 0.f);
  EXPECT_FLOAT_EQ(s.arena.defender_y()[1], 10.f);
  EXPECT_GT(s.arena.defender_x()[2], -50.f);
  for (float x : s.arena.defender_x()) EXPECT_TRUE(std::isfinite(x));
  std::vector<float> obs_self(6), mates(3 * 2 * 2), mm(3 * 2), foes(3 * 3), fm(3);
  s.arena.WriteObservation({obs_self, mates, mm, foes, fm});
  for (float x : obs_self) EXPECT_TRUE(std::isfinite(x));
}

TEST(PerimeterArenaDeathTest, StepAfterTheEndAborts) {
  PerimeterConfig c = Small(1, 1);
  c.max_ticks = 1;
  Scripted s(c);
  s.Step();
  EXPECT_DEATH(s.Step(), "call Reset");
}

// The reward landscape the learner climbs: noisy defenders (σ = 0.6, the PPO policy's
// initial noise) drifting toward the attackers (+x) must earn more than drifting away. This
// pins the diagnosis of the "flee" collapse (docs/ppo.md): fleeing is never favoured by the
// arena itself, only by a learner that trusts a bootstrapped critic.
TEST(PerimeterArena, DriftingTowardTheAttackersPaysAndFleeingDoesNot) {
  // Per episode: its length, whether it ended in a loss, its team reward, and the length
  // the spawn geometry predicts when nobody is interdicted: straight attackers close in at
  // one step (max_speed · dt) per tick, so the episode ends at the first tick on which the
  // attacker that spawned closest to the centre is within the region radius R:
  // T = ceil((min_j |a_j| − R) / step).
  struct Episode {
    int ticks = 0, predicted_ticks = 0;
    bool loss = false;
    double team_reward = 0;
  };
  auto mean_team_reward = [](float bias, double* interdictions, std::vector<Episode>* log) {
    const PerimeterConfig c;
    PerimeterArena arena(c);
    Rng spawn(7), noise(9);
    std::vector<float> actions(2 * c.num_defenders);
    double team = 0, hits = 0;
    const int episodes = 200;
    for (int e = 0; e < episodes; ++e) {
      arena.Reset(spawn);
      double nearest = 1e9;
      for (int j = 0; j < c.num_attackers; ++j)
        nearest = std::min(nearest, std::hypot(double{arena.attacker_x()[j]},
                                               double{arena.attacker_y()[j]}));
      Episode ep;
      ep.predicted_ticks =
          static_cast<int>(std::ceil((nearest - c.RegionRadius()) / c.StepLength()));
      while (!arena.done()) {
        for (auto& a : actions) a = static_cast<float>(0.6 * noise.Normal());
        for (int i = 0; i < c.num_defenders; ++i) actions[2 * i] += bias;
        const StepResult r = arena.Step(actions);
        hits += r.interdictions;
        ep.loss = r.loss;
      }
      ep.ticks = arena.tick();
      ep.team_reward = arena.episode_team_reward();
      team += ep.team_reward;
      log->push_back(ep);
    }
    *interdictions = hits / episodes;
    return team / episodes;
  };
  double toward_hits = 0, still_hits = 0, away_hits = 0;
  std::vector<Episode> toward_log, still_log, away_log;
  const double toward = mean_team_reward(0.3f, &toward_hits, &toward_log);
  const double still = mean_team_reward(0.f, &still_hits, &still_log);
  const double away = mean_team_reward(-0.3f, &away_hits, &away_log);
  EXPECT_GT(toward, still + 300) << toward << " vs " << still;
  EXPECT_GE(still, away);
  EXPECT_GT(toward_hits, 3 * still_hits + 1);
  EXPECT_EQ(away_hits, 0);

  // Fleeing defenders never interdict, so every episode is a loss at the tick the spawn
  // geometry predicts (±1 tick of float rounding), and its team reward follows from the
  // reward rules alone: D · (loss + tick · T).
  const PerimeterConfig c;
  const double D = c.num_defenders;
  ASSERT_EQ(away_log.size(), 200u);
  double predicted_mean = 0;
  for (size_t e = 0; e < away_log.size(); ++e) {
    const Episode& ep = away_log[e];
    EXPECT_TRUE(ep.loss) << "episode " << e;
    EXPECT_NEAR(ep.ticks, ep.predicted_ticks, 1) << "episode " << e;
    EXPECT_NEAR(ep.team_reward, D * (c.rewards.loss + c.rewards.tick * ep.ticks), 1e-3)
        << "episode " << e;
    predicted_mean += D * (c.rewards.loss + c.rewards.tick * ep.predicted_ticks);
  }
  predicted_mean /= static_cast<double>(away_log.size());
  EXPECT_NEAR(away, predicted_mean, D * -c.rewards.tick * 1.0);
  // The attackers' spawn disc (radius √N m around (20, 0)) bounds every length, so the mean
  // lies within D·(loss + tick·T) for T in [(20 − √10 − 3)/0.1, (20 + √10 − 3)/0.1] ticks:
  // a loss plus ≈ 150 tick costs, as in a collapsed run (≈ −1007).
  const double centre = c.EffectiveSpawnDistance(), rd = c.SpawnRadius(c.num_attackers);
  const double t_min = (centre - rd - c.RegionRadius()) / c.StepLength();
  const double t_max = (centre + rd - c.RegionRadius()) / c.StepLength();
  EXPECT_LE(away, D * (c.rewards.loss + c.rewards.tick * t_min));
  EXPECT_GE(away, D * (c.rewards.loss + c.rewards.tick * (t_max + 1)));
}

TEST(PerimeterArena, SpawnDensityIsConstantAcrossN) {
  // Points uniform in a disc of radius c·sqrt(N): all inside, half of them within r/√2,
  // so N / (π r²) is the same for every N.
  for (int n : {10, 100, 1000}) {
    PerimeterConfig c = Small(n, n);
    PerimeterArena arena(c);
    const double rd = c.SpawnRadius(n);
    const double dist = c.EffectiveSpawnDistance();
    int inner_d = 0, inner_a = 0, total = 0;
    for (int seed = 0; seed < 4000 / n + 1; ++seed) {
      Rng rng(seed);
      arena.Reset(rng);
      for (int i = 0; i < n; ++i) {
        const double r = std::hypot(arena.defender_x()[i], arena.defender_y()[i]);
        ASSERT_LE(r, rd + 1e-4);
        inner_d += r <= rd / std::sqrt(2.0);
        const double ra = std::hypot(arena.attacker_x()[i] - dist, arena.attacker_y()[i]);
        ASSERT_LE(ra, rd + 1e-4);
        inner_a += ra <= rd / std::sqrt(2.0);
      }
      total += n;
    }
    EXPECT_NEAR(static_cast<double>(inner_d) / total, 0.5, 0.03) << n;
    EXPECT_NEAR(static_cast<double>(inner_a) / total, 0.5, 0.03) << n;
    // Attackers never spawn inside the region.
    for (int j = 0; j < n; ++j)
      EXPECT_GT(std::hypot(arena.attacker_x()[j], arena.attacker_y()[j]), c.region_radius_m);
  }
}

TEST(PerimeterArena, AttackerSpawnCentreFollowsTheBearing) {
  PerimeterConfig c = Small(3, 3);
  c.attackers.bearing_deg = 90;
  PerimeterArena arena(c);
  Rng rng(5);
  arena.Reset(rng);
  EXPECT_NEAR(arena.attacker_spawn_x(), 0.f, 1e-5);
  EXPECT_NEAR(arena.attacker_spawn_y(), 20.f, 1e-5);
  c.attackers.random_bearing = true;
  PerimeterArena random_arena(c);
  std::vector<float> angles;
  for (int k = 0; k < 50; ++k) {
    random_arena.Reset(rng);
    angles.push_back(std::atan2(random_arena.attacker_spawn_y(), random_arena.attacker_spawn_x()));
    EXPECT_NEAR(std::hypot(random_arena.attacker_spawn_x(), random_arena.attacker_spawn_y()), 20.f,
                1e-4);
  }
  EXPECT_GT(*std::max_element(angles.begin(), angles.end()) -
                *std::min_element(angles.begin(), angles.end()),
            4.0);
}

TEST(PerimeterArena, SpreadAttackersFanOutWithinTheAngle) {
  PerimeterConfig c = Small(1, 200);
  c.attackers.strategy = "spread";
  c.attackers.spread_angle_deg = 120;
  PerimeterArena arena(c);
  Rng rng(2);
  arena.Reset(rng);
  std::vector<float> zeros(2, 0.f);
  arena.SetDefender(0, -100.f, 0.f);
  // Run until every attacker is within 1.2 waypoint radii; check arrival angles.
  const double wr = c.attackers.spread_waypoint_factor * c.region_radius_m;
  for (int k = 0; k < 160 && !arena.done(); ++k) arena.Step(zeros);
  double lo = 10, hi = -10;
  for (int j = 0; j < c.num_attackers; ++j) {
    const double r = std::hypot(arena.attacker_x()[j], arena.attacker_y()[j]);
    if (r > 1.2 * wr) continue;
    const double a = std::atan2(arena.attacker_y()[j], arena.attacker_x()[j]);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
    EXPECT_LE(std::abs(a), M_PI / 3 + 0.35) << j;
  }
  EXPECT_GT(hi - lo, 1.5);  // a fan of ~120°, not a single line
}

TEST(PerimeterArena, SwerveAttackersTurnAwayFromANearDefender) {
  PerimeterConfig c = Small(1, 1);
  c.attackers.strategy = "swerve";
  Scripted s(c);
  s.arena.SetAttacker(0, 10.f, 0.f);
  s.arena.SetDefender(0, 9.f, 0.5f);  // ahead, slightly to the left
  s.Step();
  EXPECT_LT(s.arena.attacker_y()[0], -0.01f);  // pushed to the right (−y)
  EXPECT_NEAR(std::hypot(s.arena.attacker_x()[0] - 10.f, s.arena.attacker_y()[0]),
              c.StepLength(), 1e-5);  // still at max speed
  // Without a defender nearby it flies straight.
  s.arena.SetDefender(0, -50.f, 0.f);
  s.arena.SetAttacker(0, 10.f, 0.f);
  s.Step();
  EXPECT_NEAR(s.arena.attacker_y()[0], 0.f, 1e-6);
}

// --- observations ---

// Buffers sized from the spec (mate_dim included: 3 with observation.mate_memory).
struct Obs {
  explicit Obs(const PerimeterSpec& s)
      : self(s.num_defenders * s.self_dim),
        mates(s.num_defenders * s.max_mates * s.mate_dim),
        mate_mask(s.num_defenders * s.max_mates),
        foes(s.num_defenders * s.max_foes * s.foe_dim),
        foe_mask(s.num_defenders * s.max_foes) {}
  PerimeterObsView view() { return {self, mates, mate_mask, foes, foe_mask}; }
  std::vector<float> self, mates, mate_mask, foes, foe_mask;
};

TEST(PerimeterObservation, AViewThatDoesNotFitTheSpecIsRefused) {
  // The mistake of issue 16: a mate buffer of 2 numbers per mate while mate_dim is 3.
  PerimeterConfig c = Small(3, 2);
  c.observation.radio_mates = true;
  c.observation.mate_memory = true;
  PerimeterArena a(c);
  Rng rng(1);
  a.Reset(rng);
  ASSERT_EQ(a.spec().mate_dim, 3);
  Obs o(a.spec());
  std::vector<float> short_mates(3 * a.spec().max_mates * 2);
  PerimeterObsView v = o.view();
  v.mates = short_mates;
  try {
    a.WriteObservation(v);
    FAIL() << "a too-small mates view was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'mates' holds 12 floats, the arena writes 18"),
              std::string::npos)
        << e.what();
  }
  v = o.view();
  v.foe_mask = v.foe_mask.subspan(1);
  EXPECT_THROW(a.WriteObservation(v), Error);
  EXPECT_NO_THROW(a.WriteObservation(o.view()));
  std::vector<float> few(3);
  EXPECT_THROW(a.Step(few), Error);
}

TEST(PerimeterObservation, IndexOrderLayoutAt3v2) {
  PerimeterConfig c = Small(3, 2);
  c.observation.scale_m = 10;
  Scripted s(c);
  s.arena.SetDefender(0, 1.f, 2.f);
  s.arena.SetDefender(1, 3.f, 4.f);
  s.arena.SetDefender(2, -5.f, 0.f);
  s.arena.SetAttacker(0, 20.f, 0.f);
  s.arena.SetAttacker(1, 0.f, 30.f, /*alive=*/false);
  Obs o(s.arena.spec());
  s.arena.WriteObservation(o.view());
  EXPECT_FLOAT_EQ(o.self[2], 0.3f);  // defender 1 self = (3, 4) / 10
  EXPECT_FLOAT_EQ(o.self[3], 0.4f);
  // Defender 1's mates: defender 0 then 2, relative to (3, 4).
  const float* m1 = o.mates.data() + 1 * 2 * 2;
  EXPECT_FLOAT_EQ(m1[0], -0.2f);
  EXPECT_FLOAT_EQ(m1[1], -0.2f);
  EXPECT_FLOAT_EQ(m1[2], -0.8f);
  EXPECT_FLOAT_EQ(m1[3], -0.4f);
  EXPECT_FLOAT_EQ(o.mate_mask[2], 1.f);
  EXPECT_FLOAT_EQ(o.mate_mask[3], 1.f);
  // Defender 1's foes: attacker 0 live, attacker 1 dead → zeros and mask 0.
  const float* f1 = o.foes.data() + 1 * 2 * 3;
  EXPECT_FLOAT_EQ(f1[0], 1.7f);
  EXPECT_FLOAT_EQ(f1[1], -0.4f);
  EXPECT_FLOAT_EQ(f1[2], 1.f);
  EXPECT_FLOAT_EQ(f1[3], 0.f);
  EXPECT_FLOAT_EQ(f1[4], 0.f);
  EXPECT_FLOAT_EQ(f1[5], 0.f);
  EXPECT_FLOAT_EQ(o.foe_mask[2], 1.f);
  EXPECT_FLOAT_EQ(o.foe_mask[3], 0.f);
  // Absolute coordinates.
  c.observation.absolute = true;
  Scripted a(c);
  a.arena.SetDefender(1, 3.f, 4.f);
  a.arena.SetAttacker(0, 20.f, 0.f);
  Obs oa(a.arena.spec());
  a.arena.WriteObservation(oa.view());
  EXPECT_FLOAT_EQ(oa.foes[1 * 6 + 0], 2.f);
  EXPECT_FLOAT_EQ(oa.foes[1 * 6 + 1], 0.f);
  EXPECT_FLOAT_EQ(oa.mates[1 * 4 + 0], -5.f);  // defender 0 at (−50, 0)
}

TEST(PerimeterObservation, HeardMaskHidesUnheardTeammates) {
  Scripted s(Small(3, 1));
  std::vector<uint8_t> heard = {0, 1, 0,   // defender 0 heard 1 only
                                1, 0, 1,   // defender 1 heard both
                                0, 0, 0};  // defender 2 heard nobody
  Obs o(s.arena.spec());
  TeammateLinks links{heard.data()};
  s.arena.WriteObservation(o.view(), &links);
  EXPECT_EQ(o.mate_mask, (std::vector<float>{1, 0, 1, 1, 0, 0}));
  EXPECT_FLOAT_EQ(o.mates[2], 0.f);  // defender 0's slot for defender 2: zeroed
  EXPECT_FLOAT_EQ(o.mates[3], 0.f);
  EXPECT_FLOAT_EQ(o.mates[1], 10.f / 20.f);  // defender 0 sees defender 1 at +10 m in y
}

// Reference for limited sensing: brute force, nearest first (ties by index).
void BruteForce(const PerimeterArena& a, const TeammateLinks* links, Obs* o) {
  const auto& s = a.spec();
  const auto& oc = a.config().observation;
  const float inv = static_cast<float>(1.0 / oc.scale_m);
  const double r2 = oc.sensing_radius_m > 0 ? oc.sensing_radius_m * oc.sensing_radius_m : INFINITY;
  const int D = s.num_defenders;
  for (int i = 0; i < D; ++i) {
    const float sx = a.defender_x()[i], sy = a.defender_y()[i];
    o->self[2 * i] = sx * inv;
    o->self[2 * i + 1] = sy * inv;
    std::vector<std::pair<float, int>> m, f;
    for (int j = 0; j < D; ++j) {
      if (j == i || (links && !links->heard[i * D + j])) continue;
      const float dx = a.defender_x()[j] - sx, dy = a.defender_y()[j] - sy;
      if (dx * dx + dy * dy <= r2) m.push_back({dx * dx + dy * dy, j});
    }
    for (int j = 0; j < s.num_attackers; ++j) {
      if (!a.attacker_alive()[j]) continue;
      const float dx = a.attacker_x()[j] - sx, dy = a.attacker_y()[j] - sy;
      if (dx * dx + dy * dy <= r2) f.push_back({dx * dx + dy * dy, j});
    }
    std::sort(m.begin(), m.end());
    std::sort(f.begin(), f.end());
    for (int k = 0; k < s.max_mates; ++k) {
      const bool on = k < static_cast<int>(m.size());
      const int j = on ? m[k].second : 0;
      o->mates[(i * s.max_mates + k) * 2] = on ? (a.defender_x()[j] - sx) * inv : 0.f;
      o->mates[(i * s.max_mates + k) * 2 + 1] = on ? (a.defender_y()[j] - sy) * inv : 0.f;
      o->mate_mask[i * s.max_mates + k] = on;
    }
    for (int k = 0; k < s.max_foes; ++k) {
      const bool on = k < static_cast<int>(f.size());
      const int j = on ? f[k].second : 0;
      o->foes[(i * s.max_foes + k) * 3] = on ? (a.attacker_x()[j] - sx) * inv : 0.f;
      o->foes[(i * s.max_foes + k) * 3 + 1] = on ? (a.attacker_y()[j] - sy) * inv : 0.f;
      o->foes[(i * s.max_foes + k) * 3 + 2] = on;
      o->foe_mask[i * s.max_foes + k] = on;
    }
  }
}

TEST(PerimeterObservation, SensingRadiusAndKNearestEqualBruteForce) {
  struct Case {
    double radius;
    int k_mates, k_foes;
    float foe_offset_m;  // attackers shifted this far in +x (queries outside their box)
  };
  for (const Case& cs : {Case{3.0, 0, 0, 0}, Case{0.0, 5, 7, 0}, Case{4.0, 6, 4, 0},
                         Case{50.0, 3, 3, 0}, Case{0.0, 9, 7, 200}, Case{0.0, 1, 80, 0}}) {
    PerimeterConfig c = Small(300, 300);
    c.observation.sensing_radius_m = cs.radius;
    c.observation.max_mates = cs.k_mates;
    c.observation.max_foes = cs.k_foes;
    PerimeterArena arena(c);
    Rng rng(11);
    arena.Reset(rng);
    // Bring the swarms together and kill some attackers so the sets are mixed.
    for (int j = 0; j < 300; ++j) {
      arena.SetAttacker(j, cs.foe_offset_m + static_cast<float>(rng.Uniform(-15, 15)),
                        static_cast<float>(rng.Uniform(-15, 15)), j % 5 != 0);
    }
    std::vector<uint8_t> heard(300 * 300);
    for (auto& h : heard) h = rng.Bernoulli(0.7);
    for (const bool with_links : {false, true}) {
      TeammateLinks links{heard.data()};
      Obs got(arena.spec()), want(arena.spec());
      arena.WriteObservation(got.view(), with_links ? &links : nullptr);
      BruteForce(arena, with_links ? &links : nullptr, &want);
      EXPECT_EQ(got.self, want.self);
      EXPECT_EQ(got.mates, want.mates) << cs.radius << " " << with_links;
      EXPECT_EQ(got.mate_mask, want.mate_mask);
      EXPECT_EQ(got.foes, want.foes);
      EXPECT_EQ(got.foe_mask, want.foe_mask);
    }
  }
}

TEST(PerimeterArena, LargeSwarmGridPathMatchesSmallRules) {
  // 200 v 200 uses the grid for interdictions; a replay of the same moves on the brute-force
  // rule (checked pair by pair here) must agree on who eliminated whom.
  PerimeterConfig c = Small(200, 200);
  PerimeterArena arena(c);
  Rng rng(4);
  arena.Reset(rng);
  for (int j = 0; j < 200; ++j)
    arena.SetAttacker(j, static_cast<float>(rng.Uniform(5, 15)), static_cast<float>(rng.Uniform(-5, 5)));
  for (int i = 0; i < 200; ++i)
    arena.SetDefender(i, static_cast<float>(rng.Uniform(5, 15)), static_cast<float>(rng.Uniform(-5, 5)));
  std::vector<float> ax(arena.attacker_x().begin(), arena.attacker_x().end());
  std::vector<float> ay(arena.attacker_y().begin(), arena.attacker_y().end());
  std::vector<float> zeros(400, 0.f);
  const StepResult r = arena.Step(zeros);
  EXPECT_GT(r.interdictions, 10);
  const float r2 = 0.25f;
  std::vector<int> used(200, 0);
  for (auto x : arena.interdictions()) {
    EXPECT_EQ(used[x.defender]++, 0);  // one per defender
    const float dx = arena.defender_x()[x.defender] - arena.attacker_x()[x.attacker];
    const float dy = arena.defender_y()[x.defender] - arena.attacker_y()[x.attacker];
    EXPECT_LE(dx * dx + dy * dy, r2 + 1e-5f);
  }
  // Maximality of the closest-first matching: no live attacker is within reach of an
  // unused defender.
  for (int j = 0; j < 200; ++j) {
    if (!arena.attacker_alive()[j]) continue;
    for (int i = 0; i < 200; ++i) {
      if (used[i]) continue;
      const float dx = arena.defender_x()[i] - arena.attacker_x()[j];
      const float dy = arena.defender_y()[i] - arena.attacker_y()[j];
      EXPECT_GT(dx * dx + dy * dy, r2) << i << " " << j;
    }
  }
}

TEST(PerimeterArena, ResetIsDeterministicAndHashChanges) {
  PerimeterArena a(Small(10, 10)), b(Small(10, 10));
  Rng r1(42), r2(42);
  a.Reset(r1);
  b.Reset(r2);
  EXPECT_EQ(a.StateHash(), b.StateHash());
  std::vector<float> zeros(20, 0.f);
  a.Step(zeros);
  EXPECT_NE(a.StateHash(), b.StateHash());
  b.Step(zeros);
  EXPECT_EQ(a.StateHash(), b.StateHash());
}

// --- radio teammates (observation.radio_mates + [radio]) ---

TEST(PerimeterRadio, FullRadioEqualsIdealKnowledge) {
  PerimeterConfig ideal = Small(6, 4);
  PerimeterConfig radio = ideal;
  radio.observation.radio_mates = true;  // radio.model = "full", no latency
  PerimeterArena a(ideal), b(radio);
  Rng ra(3), rb(3);
  a.Reset(ra);
  b.Reset(rb);
  std::vector<float> act(12);
  Rng pol(1);
  for (int t = 0; t < 20 && !a.done(); ++t) {
    Obs oa(a.spec()), ob(b.spec());
    a.WriteObservation(oa.view());
    b.WriteObservation(ob.view());
    EXPECT_EQ(oa.mates, ob.mates);
    EXPECT_EQ(oa.mate_mask, ob.mate_mask);
    EXPECT_EQ(oa.foes, ob.foes);
    for (auto& x : act) x = static_cast<float>(pol.Uniform(-1, 1));
    a.Step(act);
    b.Step(act);
  }
  EXPECT_EQ(a.defender_x()[0], b.defender_x()[0]);  // spawns unchanged by the radio
  EXPECT_GT(b.episode_messages(), 0);
}

TEST(PerimeterRadio, DiskRadioHearsOnlyWithinRange) {
  PerimeterConfig c = Small(5, 2);
  c.observation.radio_mates = true;
  c.radio.model = "disk";
  c.radio.range_m = 3.0;
  PerimeterArena a(c);
  Rng rng(1);
  a.Reset(rng);
  const float px[5] = {0, 2, 4, 10, 12.5f};
  for (int i = 0; i < 5; ++i) a.SetDefender(i, px[i], 0.f);
  std::vector<float> zeros(10, 0.f);
  a.Step(zeros);  // the round after the set-up
  Obs o(a.spec());
  a.WriteObservation(o.view());
  for (int i = 0; i < 5; ++i) {
    int s = 0;
    for (int j = 0; j < 5; ++j) {
      if (j == i) continue;
      const bool in_range = std::abs(px[i] - px[j]) <= 3.0f;
      EXPECT_EQ(o.mate_mask[i * 4 + s], in_range ? 1.f : 0.f) << i << "<-" << j;
      EXPECT_EQ(a.Heard(i, j), in_range);
      if (in_range) {
        EXPECT_FLOAT_EQ(o.mates[(i * 4 + s) * 2], (px[j] - px[i]) / 20.f);
      }
      ++s;
    }
  }
}

TEST(PerimeterRadio, LatencyDeliversOldPositions) {
  PerimeterConfig c = Small(2, 1);
  c.observation.radio_mates = true;
  c.radio.latency_rounds = 1;
  PerimeterArena a(c);
  Rng rng(1);
  a.Reset(rng);
  Obs o(a.spec());
  a.WriteObservation(o.view());
  EXPECT_EQ(o.mate_mask, (std::vector<float>{0, 0}));  // nothing arrives in round 0
  const float x1 = a.defender_x()[1], y1 = a.defender_y()[1];
  std::vector<float> act = {0, 0, 1, 0};  // defender 1 moves +x by 0.1 m
  a.Step(act);
  a.WriteObservation(o.view());
  EXPECT_EQ(o.mate_mask[0], 1.f);
  // Defender 0 sees defender 1 where it was one tick ago.
  EXPECT_NEAR(o.mates[0], (x1 - a.defender_x()[0]) / 20.f, 1e-6);
  EXPECT_NEAR(o.mates[1], (y1 - a.defender_y()[0]) / 20.f, 1e-6);
  EXPECT_GT(a.defender_x()[1], x1 + 0.09f);
}

TEST(PerimeterRadio, MemoryKeepsTheLastPositionWithItsAge) {
  PerimeterConfig c = Small(2, 1);
  c.observation.radio_mates = true;
  c.observation.mate_memory = true;
  c.observation.age_scale_s = 1.0;
  c.radio.model = "disk";
  c.radio.range_m = 1.0;
  PerimeterArena a(c);
  EXPECT_EQ(a.spec().mate_dim, 3);
  Rng rng(1);
  a.Reset(rng);
  a.SetDefender(0, 0.f, 0.f);
  a.SetDefender(1, 0.45f, 0.f);
  std::vector<float> act = {0, 0, 1, 0};  // defender 1 flies away along +x
  a.Step(act);                     // heard at x = 0.55; last heard at 0.95 (tick 5)
  Obs o(a.spec());
  for (int t = 0; t < 10; ++t) a.Step(act);  // tick 11, at 1.55: out of range
  a.WriteObservation(o.view());
  EXPECT_EQ(o.mate_mask[0], 1.f);               // still remembered
  EXPECT_NEAR(o.mates[0], 0.95f / 20.f, 1e-5);  // where it was last heard
  EXPECT_NEAR(o.mates[2], 0.6f, 1e-5);          // 6 ticks old = 0.6 s
  EXPECT_FALSE(a.Heard(0, 1));
}

TEST(PerimeterRadio, BadRadioConfigIsAnError) {
  PerimeterConfig c = Small(2, 1);
  c.observation.mate_memory = true;  // without radio_mates
  EXPECT_THROW(PerimeterArena{c}, Error);
  c.observation.radio_mates = true;
  c.radio.model = "telepathy";
  EXPECT_THROW(PerimeterArena{c}, Error);
}

}  // namespace
}  // namespace counterswarm::env::perimeter
