// The scripted dogfight pilot (issue 11): it beats the uniform random actor from either seat
// and a hovering actor by interdiction, in both observation frames; from scripted states it
// turns towards the opponent, closes to its standoff, sidesteps and climbs out of the
// opponent's cone and keeps off the ground; it decodes the egocentric observation to the
// same actions as the world one; its actions stay finite and in [-1, 1] for any input; Act
// is allocation-free and ActBatch agrees with it; params and sizes are validated. Pilot vs
// pilot is reported (sanity only).
//
// Measured numbers (docs/dogfight.md "Scripted pilot"): run this binary; each match prints
// its outcome counts ("pilot0 vs random: ...").
#include "counterswarm/baselines/dogfight_pilot.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "counterswarm/common/rng.h"
#include "counterswarm/env/dogfight/dogfight_env.h"
#include "counterswarm/physics/airframe.h"
#include "counterswarm/physics/dynamics.h"
#include "counterswarm/math/rotations.h"
#include "support/allocation_counter.h"
#include "support/error_of.h"
#include "support/random_floats.h"


namespace counterswarm::baselines {
namespace {

using counterswarm::testing::ErrorOf;
using env::dogfight::DogfightConfig;
using env::dogfight::DogfightEnv;
using env::dogfight::kDogfightActionDim;
using env::dogfight::kDroneObsDim;
using env::dogfight::kNumAgents;
using env::dogfight::Termination;

constexpr int kObs = kDogfightPilotObsDim;
constexpr int kAct = kDogfightActionDim;
constexpr double kPi = 3.14159265358979323846;

// Who flies a seat.
enum class Actor { kPilot, kRandom, kHover };

// One env's observation buffers and the per-agent 16-number rows the pilot reads.
struct ObsBuffers {
  ObsBuffers() {
    view.num_fields = 2;
    view.field[env::dogfight::kSelf] = self;
    view.field[env::dogfight::kOpponent] = opp;
  }
  // Agent i's row: self[i] then opponent[i].
  std::array<float, kObs> Row(int i) const {
    std::array<float, kObs> r{};
    for (int j = 0; j < kDroneObsDim; ++j) {
      r[j] = self[i * kDroneObsDim + j];
      r[kDroneObsDim + j] = opp[i * kDroneObsDim + j];
    }
    return r;
  }
  std::array<float, kNumAgents * kDroneObsDim> self{}, opp{};
  env::ObsView view;
};

// Outcome counts of a series of episodes, by termination case (the env's rules: ties —
// time-out, distance, both interdicted, double crash — go to the trainer).
struct Tally {
  int episodes = 0;
  int trainee_wins = 0;
  std::array<int, 8> cases{};  // by termination case 1–7
  double mean_length = 0.0;    // ticks
  int count(Termination t) const { return cases[static_cast<int>(t)]; }
  double rate(Termination t) const { return static_cast<double>(count(t)) / episodes; }
  double trainee_win_rate() const { return static_cast<double>(trainee_wins) / episodes; }
  std::string Summary() const {
    std::string s = fmt::format("trainee wins {}/{}; cases", trainee_wins, episodes);
    for (int c = 1; c <= 7; ++c) {
      s += fmt::format(" {}={}", env::dogfight::TerminationName(static_cast<Termination>(c)),
                       cases[c]);
    }
    return s + fmt::format("; mean length {:.0f} ticks", mean_length);
  }
};

// Plays `episodes` episodes of `config` (episode k resets from Rng(seed, k); the random
// actor of episode k draws from Rng(seed + 1, k)), agent 0 flown by `a0`, agent 1 by `a1`;
// prints the tally under `name`.
Tally Play(const char* name, const DogfightConfig& config, Actor a0, Actor a1, int episodes,
           uint64_t seed, const DogfightPilotParams& params = {}) {
  DogfightEnv env(config);
  const DogfightPilot pilot(config, params);
  ObsBuffers buf;
  std::array<float, kNumAgents * kAct> actions{};
  const Actor actor[kNumAgents] = {a0, a1};
  Tally tally;
  double length = 0.0;
  for (int k = 0; k < episodes; ++k) {
    Rng rng(seed, static_cast<uint64_t>(k));
    Rng random_actor(seed + 1, static_cast<uint64_t>(k));
    env.Reset(rng);
    while (!env.done()) {
      env.WriteObservation(buf.view);
      for (int i = 0; i < kNumAgents; ++i) {
        const std::span<float> a(&actions[i * kAct], kAct);
        switch (actor[i]) {
          case Actor::kPilot: pilot.Act(buf.Row(i), a); break;
          case Actor::kRandom:
            for (float& x : a) x = static_cast<float>(random_actor.Uniform(-1, 1));
            break;
          case Actor::kHover:
            for (float& x : a) x = 0.f;
            break;
        }
      }
      env.Step(actions);
    }
    ++tally.episodes;
    ++tally.cases[static_cast<int>(env.termination())];
    if (env::dogfight::Victor(env.termination()) == env::dogfight::kTrainee) ++tally.trainee_wins;
    length += env.tick();
  }
  tally.mean_length = length / episodes;
  std::printf("%s: %s\n", name, tally.Summary().c_str());
  return tally;
}

constexpr int kEpisodes = 100;

// --- Matches against the reference actors.

TEST(DogfightPilot, BeatsRandomAsTrainee) {
  // Measured: 98/100 trainee wins (97 by interdiction, 1 random crash; 2 trainer
  // interdictions).
  const Tally t = Play("pilot0 vs random", DogfightConfig{}, Actor::kPilot, Actor::kRandom,
                       kEpisodes, 1);
  EXPECT_GE(t.trainee_win_rate(), 0.85);
  EXPECT_GE(t.rate(Termination::kTraineeInterdicts), 0.80);
}

TEST(DogfightPilot, BeatsRandomAsTrainer) {
  // The pilot in seat 1: the trainee's view is the random actor's. Measured: 98/100 trainer
  // interdictions (the pilot's own wins), 2 trainee interdictions.
  const Tally t = Play("random vs pilot1", DogfightConfig{}, Actor::kRandom, Actor::kPilot,
                       kEpisodes, 2);
  EXPECT_GE(t.rate(Termination::kTrainerInterdicts), 0.85);
  EXPECT_LE(t.trainee_win_rate(), 0.10);
}

TEST(DogfightPilot, BeatsHoverByInterdiction) {
  // A hovering opponent (zero actions: set-points kept at rest and at its spawn yaw) is
  // approached on its flank or tail and interdicted. Measured: 100/100 case 5 as trainee,
  // 100/100 case 6 as trainer.
  const Tally t0 = Play("pilot0 vs hover", DogfightConfig{}, Actor::kPilot, Actor::kHover,
                        kEpisodes, 3);
  EXPECT_GE(t0.rate(Termination::kTraineeInterdicts), 0.90);
  const Tally t1 = Play("hover vs pilot1", DogfightConfig{}, Actor::kHover, Actor::kPilot,
                        kEpisodes, 4);
  EXPECT_GE(t1.rate(Termination::kTrainerInterdicts), 0.90);
}

TEST(DogfightPilot, BeatsRandomInEgocentricFrame) {
  // Measured: 98/100 trainee wins (1 trainer interdiction, 1 both).
  DogfightConfig c;
  c.obs.frame = "egocentric";
  const Tally t = Play("egocentric pilot0 vs random", c, Actor::kPilot, Actor::kRandom,
                       kEpisodes, 5);
  EXPECT_GE(t.trainee_win_rate(), 0.85);
}

TEST(DogfightPilot, PilotVsPilotReport) {
  // Sanity only: two pilots meet head-on or chase; most episodes end in a confrontation,
  // the rest in a time-out where both keep evading, and neither crashes. Measured: 29
  // trainee interdicts, 29 trainer interdicts, 25 both (case 7, a trainer win), 17
  // time-outs, no crash.
  const Tally t = Play("pilot0 vs pilot1", DogfightConfig{}, Actor::kPilot, Actor::kPilot,
                       kEpisodes, 6);
  const int confrontations = t.count(Termination::kTraineeInterdicts) +
                             t.count(Termination::kTrainerInterdicts) +
                             t.count(Termination::kBothInterdict);
  EXPECT_GE(confrontations, 60);
  EXPECT_LE(t.count(Termination::kTraineeCrash) + t.count(Termination::kTrainerCrash), 5);
  EXPECT_EQ(t.count(Termination::kDistance), 0);
}

// --- Scripted states: what each part of the strategy does.

// A drone at p with heading yaw, moving at v (the env starts the set-points there too).
physics::QuadrotorState Drone(const Eigen::Vector3d& p, double yaw,
                              const Eigen::Vector3d& v = Eigen::Vector3d::Zero()) {
  physics::QuadrotorState s = physics::HoveringState(physics::GenericQuad(), p, yaw);
  s.v_WB = v;
  return s;
}

// The pilot's action for agent `agent` of an env reset to the two given drones.
std::array<float, kAct> ActAt(const DogfightConfig& config, const DogfightPilotParams& params,
                              const physics::QuadrotorState& trainee,
                              const physics::QuadrotorState& trainer, int agent = 0) {
  DogfightEnv env(config);
  env.ResetTo(trainee, trainer);
  ObsBuffers buf;
  env.WriteObservation(buf.view);
  std::array<float, kAct> a{};
  DogfightPilot(config, params).Act(buf.Row(agent), a);
  return a;
}

TEST(DogfightPilot, TurnsTowardsTheOpponent) {
  const DogfightConfig c;
  const auto self = Drone({0, 0, 40}, 0.0);
  // Opponent 30 m to the left: turn left (CCW, a[3] > 0) at the capped turn rate.
  const auto left = ActAt(c, {}, self, Drone({0, 30, 40}, 0.0));
  EXPECT_GT(left[3], 0.3f);
  const auto right = ActAt(c, {}, self, Drone({0, -30, 40}, 0.0));
  EXPECT_LT(right[3], -0.3f);
  // Dead ahead and hovering: no turn; accelerate towards it (+x).
  const auto ahead = ActAt(c, {}, self, Drone({30, 0, 40}, 0.0));
  EXPECT_NEAR(ahead[3], 0.f, 1e-3f);
  EXPECT_GT(ahead[0], 0.4f);  // at the max_accel_mps2 cap: 5 m/s² · 20 ms / 0.2 m/s = 0.5
  EXPECT_NEAR(ahead[1], 0.f, 1e-3f);
  // The same seen from the trainer's seat (agent 1 reads its own-first row).
  const auto seat1 = ActAt(c, {}, Drone({0, 30, 40}, 0.0), self, /*agent=*/1);
  EXPECT_GT(seat1[3], 0.3f);
}

// Flies the pilot (agent 0) against an opponent hovering 60 m to its left (facing away)
// for 300 ticks; returns the heading overshoot past the bearing (rad), the ticks until the
// heading is within 5° of the bearing, and the top speed (m/s).
struct StepResponse {
  double overshoot_rad = 0, top_speed_mps = 0;
  int settle_ticks = -1;
};
StepResponse TurnAndClose(const DogfightPilotParams& params) {
  const DogfightConfig c;
  DogfightEnv env(c);
  const DogfightPilot pilot(c, params);
  env.ResetTo(Drone({0, 0, 40}, 0.0), Drone({0, 60, 40}, kPi / 2));
  ObsBuffers buf;
  std::array<float, kNumAgents * kAct> actions{};
  StepResponse r;
  for (int t = 0; t < 300 && !env.done(); ++t) {
    env.WriteObservation(buf.view);
    pilot.Act(buf.Row(0), std::span<float>(actions.data(), kAct));
    env.Step(actions);
    const auto& self = env.world().state(0);
    const Eigen::Vector3d d = env.world().state(1).p_WB - self.p_WB;
    const double e = math::WrapAngle(std::atan2(d.y(), d.x()) - math::YawOf(self.q_WB));
    r.overshoot_rad = std::max(r.overshoot_rad, -e);  // the turn is CCW: past = e < 0
    if (std::abs(e) < 5 * kPi / 180 && r.settle_ticks < 0) r.settle_ticks = t;
    r.top_speed_mps = std::max(r.top_speed_mps, self.v_WB.norm());
  }
  return r;
}

TEST(DogfightPilot, TurnsAndClosesWithoutRinging) {
  // The stateless loops (set-point rate ∝ observed error, see dogfight_pilot.h) are damped.
  // Measured with the defaults: a 90° turn settles within 5° in 74 ticks (1.5 s) with
  // 0.17 rad (10°) overshoot — inside the cone's 15° half-angle — and the approach tops
  // out at 8.08 m/s for an 8 m/s cap.
  const StepResponse r = TurnAndClose({});
  std::printf("90° turn: settles in %d ticks, overshoot %.3f rad, top speed %.2f m/s\n",
              r.settle_ticks, r.overshoot_rad, r.top_speed_mps);
  EXPECT_GE(r.settle_ticks, 0);
  EXPECT_LE(r.settle_ticks, 100);
  EXPECT_LT(r.overshoot_rad, 0.26);
  EXPECT_LT(r.top_speed_mps, DogfightPilotParams{}.approach_speed_mps + 0.5);
}

TEST(DogfightPilot, KeepsItsStandoff) {
  // 3 m behind a hovering opponent that faces away (its tail): back off to the standoff.
  const DogfightConfig c;
  const auto close = ActAt(c, {}, Drone({0, 0, 40}, 0.0), Drone({3, 0, 40}, 0.0));
  EXPECT_LT(close[0], -0.1f);
  // 20 m behind it: close in.
  const auto far = ActAt(c, {}, Drone({0, 0, 40}, 0.0), Drone({20, 0, 40}, 0.0));
  EXPECT_GT(far[0], 0.1f);
}

TEST(DogfightPilot, EvadesTheOpponentsCone) {
  // The opponent 10 m ahead faces us (yaw π): we are on its cone axis. With the flank turn
  // off, only the evasion moves us sideways: to its left, (0, -1), and up.
  const DogfightConfig c;
  DogfightPilotParams p;
  p.flank_angle_rad = 0.0;
  const auto self = Drone({0, 0, 40}, 0.0);
  const auto facing = ActAt(c, p, self, Drone({10, 0, 40}, kPi));
  EXPECT_LT(facing[1], -0.1f);
  EXPECT_GT(facing[2], 0.02f);
  // The same opponent facing away: no threat, no sidestep or climb.
  const auto away = ActAt(c, p, self, Drone({10, 0, 40}, 0.0));
  EXPECT_NEAR(away[1], 0.f, 1e-3f);
  EXPECT_NEAR(away[2], 0.f, 1e-3f);
  // Evasion off: no sidestep even when facing.
  p.evade_speed_mps = 0.0;
  p.evade_climb_mps = 0.0;
  const auto off = ActAt(c, p, self, Drone({10, 0, 40}, kPi));
  EXPECT_NEAR(off[1], 0.f, 1e-3f);
  // With the flank turn on (default) the approach also swings to the opponent's left.
  const auto flank = ActAt(c, {}, self, Drone({10, 0, 40}, kPi));
  EXPECT_LT(flank[1], facing[1]);
}

TEST(DogfightPilot, EvadesAheadOfTime) {
  // Closing at 8 m/s on an opponent 30 m ahead that faces us: outside its inflated cone
  // (1.5 · 15 m = 22.5 m) now, inside it evade_lookahead_s = 1 s from now: sidestep (to
  // its left, (0, -1)) and stop closing along its axis. Without the look-ahead: neither.
  const DogfightConfig c;
  DogfightPilotParams p;
  p.flank_angle_rad = 0.0;
  const auto self = Drone({0, 0, 40}, 0.0, {8, 0, 0});
  const auto opp = Drone({30, 0, 40}, kPi);
  const auto ahead = ActAt(c, p, self, opp);
  EXPECT_LT(ahead[1], -0.1f);
  p.evade_lookahead_s = 0.0;
  const auto now = ActAt(c, p, self, opp);
  EXPECT_NEAR(now[1], 0.f, 1e-3f);
  EXPECT_LT(ahead[0], -0.1f);  // the hold brakes; the plain approach keeps its 8 m/s
  EXPECT_NEAR(now[0], 0.f, 1e-3f);
}

TEST(DogfightPilot, StaysAboveTheFloor) {
  // The opponent skims the ground at 1 m; we are at 3 m: climb to min_altitude_m (5 m)
  // rather than follow it down.
  const DogfightConfig c;
  const auto a = ActAt(c, {}, Drone({0, 0, 3}, 0.0), Drone({20, 0, 1}, 0.0));
  EXPECT_GT(a[2], 0.05f);
  // And descends towards an opponent below it when high up.
  const auto b = ActAt(c, {}, Drone({0, 0, 60}, 0.0), Drone({20, 0, 30}, 0.0));
  EXPECT_LT(b[2], -0.05f);
}

// --- Observation decoding.

TEST(DogfightPilot, EgocentricDecodesToTheWorldActions) {
  // Two envs, one per frame, stepped with the same actions, stay in the same state (the
  // frame changes only the observation); the pilot's actions from either observation agree.
  DogfightConfig world_c, ego_c;
  ego_c.obs.frame = "egocentric";
  DogfightEnv world_env(world_c), ego_env(ego_c);
  const DogfightPilot world_pilot(world_c), ego_pilot(ego_c);
  ObsBuffers wb, eb;
  std::array<float, kNumAgents * kAct> actions{};
  std::array<float, kAct> ego_action{};
  double worst = 0.0;
  int64_t compared = 0;
  for (int k = 0; k < 10; ++k) {
    Rng r1(7, k), r2(7, k), random_actor(8, k);
    world_env.Reset(r1);
    ego_env.Reset(r2);
    while (!world_env.done()) {
      ASSERT_EQ(world_env.StateHash(), ego_env.StateHash());
      world_env.WriteObservation(wb.view);
      ego_env.WriteObservation(eb.view);
      for (int i = 0; i < kNumAgents; ++i) {
        const std::span<float> a(&actions[i * kAct], kAct);
        world_pilot.Act(wb.Row(i), a);
        ego_pilot.Act(eb.Row(i), ego_action);
        for (int j = 0; j < kAct; ++j) worst = std::max(worst, std::abs(double(a[j]) - ego_action[j]));
        ++compared;
      }
      // Agent 1 random half of the time, so the states are not only pilot-vs-pilot ones.
      if (k % 2 == 1) {
        for (int j = 0; j < kAct; ++j)
          actions[kAct + j] = static_cast<float>(random_actor.Uniform(-1, 1));
      }
      world_env.Step(actions);
      ego_env.Step(actions);
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_LT(worst, 2e-3) << "over " << compared << " observations";
  std::printf("egocentric vs world: largest action difference %.2g over %lld observations\n", worst,
              static_cast<long long>(compared));
}

TEST(DogfightPilot, ActionsFiniteAndBoundedForAnyInput) {
  for (const char* frame : {"world", "egocentric"}) {
    DogfightConfig c;
    c.obs.frame = frame;
    const DogfightPilot pilot(c);
    const float specials[] = {std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity(),
                              std::numeric_limits<float>::max(),
                              -std::numeric_limits<float>::max(),
                              std::numeric_limits<float>::denorm_min(),
                              0.f,
                              -0.f,
                              1e30f};
    const float scales[] = {0.5f, 1.f, 3.f, 1e6f};
    int checked = 0;
    for (uint32_t s = 0; s < 4000; ++s) {
      std::vector<float> obs = counterswarm::testing::RandomFloats(kObs, s, scales[s % 4]);
      // Every 3rd observation gets special values in a few places.
      if (s % 3 == 0) {
        for (int j = 0; j < 1 + static_cast<int>(s % 5); ++j)
          obs[(s * 7 + j * 5) % kObs] = specials[(s + j) % std::size(specials)];
      }
      std::array<float, kAct> a{};
      pilot.Act(obs, a);
      for (float x : a) {
        ASSERT_TRUE(std::isfinite(x)) << frame << " observation " << s;
        ASSERT_GE(x, -1.f);
        ASSERT_LE(x, 1.f);
      }
      ++checked;
    }
    // All-NaN and all-infinite observations.
    for (float v : specials) {
      std::array<float, kObs> obs;
      obs.fill(v);
      std::array<float, kAct> a{};
      pilot.Act(obs, a);
      for (float x : a) {
        ASSERT_TRUE(std::isfinite(x));
        ASSERT_LE(std::abs(x), 1.f);
      }
    }
    EXPECT_EQ(checked, 4000);
  }
}

// --- The interface.

TEST(DogfightPilot, ActBatchMatchesActAndIsAllocationFree) {
  const DogfightConfig c;
  const DogfightPilot pilot(c);
  constexpr int64_t n = 64;
  std::vector<float> obs = counterswarm::testing::RandomFloats(n * kObs, 3, 0.6f);
  std::vector<float> batch(n * kAct, NAN), single(kAct);
  const int64_t before = counterswarm::testing::AllocationCount();
  pilot.ActBatch(obs, n, batch);
  for (int rep = 0; rep < 100; ++rep) pilot.Act(std::span<const float>(obs).first(kObs), single);
  EXPECT_EQ(counterswarm::testing::AllocationCount(), before);
  for (int64_t i = 0; i < n; ++i) {
    pilot.Act(std::span<const float>(obs).subspan(i * kObs, kObs), single);
    for (int j = 0; j < kAct; ++j) EXPECT_EQ(batch[i * kAct + j], single[j]) << i << "," << j;
  }
  // Not every action is zero (the observations are not degenerate).
  double sum = 0;
  for (float x : batch) sum += std::abs(x);
  EXPECT_GT(sum, 1.0);
  pilot.ActBatch({}, 0, {});  // an empty batch is fine

  // ActFields: the same rows split into the two fields, as a BatchedEnv lays them out.
  std::vector<float> self(n * kDroneObsDim), opp(n * kDroneObsDim), fields(n * kAct, NAN);
  for (int64_t i = 0; i < n; ++i) {
    for (int j = 0; j < kDroneObsDim; ++j) {
      self[i * kDroneObsDim + j] = obs[i * kObs + j];
      opp[i * kDroneObsDim + j] = obs[i * kObs + kDroneObsDim + j];
    }
  }
  const int64_t before_fields = counterswarm::testing::AllocationCount();
  pilot.ActFields(self, opp, n, fields);
  EXPECT_EQ(counterswarm::testing::AllocationCount(), before_fields);
  EXPECT_EQ(fields, batch);
  EXPECT_NE(ErrorOf([&] { pilot.ActFields(self, std::span<const float>(opp).first(8), 2, fields); })
                .find("batch of 2"),
            std::string::npos);

  // Rows of 20 (obs.setpoints): the same actions from the first 16 numbers of each row.
  constexpr int kWide = kObs + 4;
  std::vector<float> wide(n * kWide, 5.f), wide_act(n * kAct, NAN);
  for (int64_t i = 0; i < n; ++i)
    std::copy_n(&obs[i * kObs], kObs, &wide[i * kWide]);
  pilot.ActBatch(wide, n, wide_act, kWide);
  EXPECT_EQ(wide_act, batch);
  EXPECT_NE(ErrorOf([&] { pilot.ActBatch(wide, n, wide_act, 15); }).find("at least 16"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { pilot.ActBatch(obs, n, wide_act, kWide); }).find("need 1280"),
            std::string::npos);
}

TEST(DogfightPilot, RejectsBadSizes) {
  const DogfightPilot pilot{DogfightConfig{}};
  std::vector<float> obs(kObs), act(kAct);
  EXPECT_NE(ErrorOf([&] { pilot.Act(std::span<const float>(obs).first(15), act); })
                .find("observation has 15 numbers, expected 16"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { pilot.Act(obs, std::span<float>(act).first(3)); }).find("action"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { pilot.ActBatch(obs, 2, act); }).find("batch of 2"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { pilot.ActBatch(obs, -1, act); }).find(">= 0"), std::string::npos);
}

TEST(DogfightPilot, ParamsValidateAndLoad) {
  DogfightPilotParams p;
  EXPECT_EQ(ErrorOf([&] { p.Validate(); }), "");
  p.yaw_gain_per_s = 0.0;
  EXPECT_NE(ErrorOf([&] { p.Validate(); }).find("yaw_gain_per_s must be > 0"), std::string::npos);
  p = {};
  p.evade_cone_scale = 0.5;
  EXPECT_NE(ErrorOf([&] { p.Validate(); }).find("evade_cone_scale"), std::string::npos);
  p = {};
  p.flank_angle_rad = 4.0;
  EXPECT_NE(ErrorOf([&] { p.Validate(); }).find("flank_angle_rad"), std::string::npos);
  p = {};
  p.lead_time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(ErrorOf([&] { p.Validate(); }).find("lead_time_s"), std::string::npos);
  p = {};
  p.min_altitude_m = 115.0;  // above ceiling 120 − margin 10
  EXPECT_NE(ErrorOf([&] { DogfightPilot(DogfightConfig{}, p); }).find("min_altitude_m"),
            std::string::npos);
  DogfightConfig bad_env;
  bad_env.obs.frame = "polar";
  EXPECT_NE(ErrorOf([&] { DogfightPilot{bad_env}; }).find("obs.frame"), std::string::npos);

  // Visit drives TOML loading (strict: unknown keys are errors).
  const toml::table t = config::ParseToml("standoff_m = 8.5\nevade_speed_mps = 2.0\n", "p.toml");
  DogfightPilotParams loaded;
  config::Reader r(t, "p.toml");
  loaded.Visit(r);
  r.Finish();
  EXPECT_EQ(loaded.standoff_m, 8.5);
  EXPECT_EQ(loaded.evade_speed_mps, 2.0);
  const toml::table u = config::ParseToml("standof_m = 8.5\n", "u.toml");
  EXPECT_NE(ErrorOf([&] {
              DogfightPilotParams q;
              config::Reader ru(u, "u.toml");
              q.Visit(ru);
              ru.Finish();
            }).find("standof_m"),
            std::string::npos);
}

}  // namespace
}  // namespace counterswarm::baselines
