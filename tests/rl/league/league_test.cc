// A tiny league end to end (two short generations, resumed in between), the tournament's
// bookkeeping and Elo, and the league's bad-input errors.
#include "counterswarm/rl/league/league.h"

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/io/checkpoint.h"
#include "counterswarm/io/replay.h"
#include "counterswarm/rl/league/player.h"
#include "counterswarm/rl/league/tournament.h"
#include "support/error_of.h"
#include "support/temp_dir.h"

namespace counterswarm::rl::league {
namespace {

namespace fs = std::filesystem;

LeagueConfig Tiny(int generations) {
  LeagueConfig c;
  c.seed = 3;
  c.league.generations = generations;
  c.league.steps_per_generation = 3000;
  c.league.metrics_every_episodes = 5;
  c.sac.num_envs = 4;
  c.sac.hidden = 32;
  c.sac.batch_size = 32;
  c.sac.learning_starts = 200;
  c.sac.gradient_steps_per_sample = 0.25;
  c.env.episode_s = 4.0;
  return c;
}

TEST(League, TrainsGenerationsIntoAPoolAndResumesAfterTheFinishedOnes) {
  counterswarm::testing::TempDir dir;
  const fs::path out = dir.path() / "league";
  RunLeague(Tiny(1), out, /*resume=*/false, "test", /*progress=*/false);
  auto pool = ReadPool(out);
  ASSERT_EQ(pool.size(), 1u);
  EXPECT_EQ(pool[0].name, "g1");
  const std::string g1_metrics = io::ReadFile(out / "generations/g1/metrics.csv");
  EXPECT_NE(g1_metrics.find("n_trainee_interdicts"), std::string::npos);
  EXPECT_NE(g1_metrics.find("opponent_generation"), std::string::npos);
  // A second run with more generations continues: g1 is not trained again.
  const LeagueSummary s = RunLeague(Tiny(2), out, /*resume=*/true, "test", false);
  pool = ReadPool(out);
  ASSERT_EQ(pool.size(), 2u);
  EXPECT_EQ(pool[1].name, "g2");
  EXPECT_EQ(pool[1].generation, 2);
  EXPECT_EQ(io::ReadFile(out / "generations/g1/metrics.csv"), g1_metrics);
  EXPECT_EQ(s.pool, (std::vector<std::string>{"g1", "g2"}));
  // Sample replays of every generation, loadable by the project's reader.
  for (const char* f : {"g1/replays/vs_random.json", "g1/replays/vs_scripted.json",
                        "g2/replays/vs_g1.json"}) {
    const io::Replay replay = io::LoadReplay(out / "generations" / f);
    EXPECT_EQ(replay.env, "dogfight") << f;
    EXPECT_EQ(replay.channels.at("health"), 1);
    EXPECT_GT(replay.num_frames(), 1);
  }
  // Generation 2 started from generation 1's networks and trained on: they differ now.
  auto p1 = LoadActorPlayer(out / pool[0].policy, 16, 4, true, "g1");
  auto p2 = LoadActorPlayer(out / pool[1].policy, 16, 4, true, "g2");
  std::vector<float> obs(16, 0.1f), a1(4), a2(4);
  Rng rng(1);
  p1->Act(obs, 1, rng, a1);
  p2->Act(obs, 1, rng, a2);
  EXPECT_NE(a1, a2);
  // The policy files hold no replay buffer; a policy of other dimensions is refused.
  const io::Checkpoint ck = io::ReadCheckpoint(out / pool[0].policy, "sac");
  EXPECT_EQ(ck.Find("sac.replay"), nullptr);
  EXPECT_NE(testing::ErrorOf([&] { LoadActorPlayer(out / pool[0].policy, 22, 4, true, "x"); })
                .find("takes 16 observation numbers to 4 actions; this arena needs 22"),
            std::string::npos);
  // A corrupt policy is reported, never used.
  std::string bytes = io::ReadFile(out / pool[0].policy);
  bytes[bytes.size() - 3] ^= 0x55;
  io::AtomicWriteFile(dir.path() / "bad.ckpt", bytes);
  EXPECT_NE(testing::ErrorOf([&] { LoadActorPlayer(dir.path() / "bad.ckpt", 16, 4, true, "x"); })
                .find("checksum"),
            std::string::npos);
  // Starting over the same directory without --resume is refused.
  EXPECT_NE(testing::ErrorOf([&] { RunLeague(Tiny(2), out, false, "test", false); })
                .find("already holds a league"),
            std::string::npos);
}

// Column `name` of a league generation's metrics.csv, one value per row.
std::vector<double> Column(const fs::path& metrics, const std::string& name) {
  std::istringstream in(io::ReadFile(metrics));
  auto split = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
    return out;
  };
  std::string line;
  std::getline(in, line);
  const auto names = split(line);
  const auto at = std::find(names.begin(), names.end(), name);
  EXPECT_NE(at, names.end()) << "no column " << name << " in " << metrics;
  std::vector<double> values;
  while (at != names.end() && std::getline(in, line)) {
    const auto row = split(line);
    values.push_back(std::stod(row.at(at - names.begin())));
  }
  return values;
}
double FirstRowAlpha(const fs::path& metrics) {
  const auto alpha = Column(metrics, "alpha");
  return alpha.empty() ? NAN : alpha[0];
}

TEST(League, GenerationTwoInheritsAlphaOrStartsFromTheInitialOne) {
  counterswarm::testing::TempDir dir;
  RunLeague(Tiny(1), dir.path() / "a", false, "test", false);
  fs::copy(dir.path() / "a", dir.path() / "b", fs::copy_options::recursive);
  // The last α of generation 1 (in its policy file) is where generation 2 starts, unless
  // it starts from sac.initial_alpha (given for generation 2 alone on --resume).
  const auto g1 = sac::LearnerFromCheckpoint(
      io::ReadCheckpoint(dir.path() / "a/generations/g1/policy.ckpt", "sac"), "g1");
  const double g1_last = std::exp(g1->log_alpha());
  LeagueConfig inherit = Tiny(2), reset = Tiny(2);
  reset.league.inherit_alpha = false;
  reset.sac.initial_alpha = 0.3;
  ASSERT_GT(std::abs(g1_last - reset.sac.initial_alpha), 0.1);
  RunLeague(inherit, dir.path() / "a", true, "test", false);
  RunLeague(reset, dir.path() / "b", true, "test", false);
  // The first row's mean α already includes a few dozen updates that lower it a little.
  EXPECT_NEAR(FirstRowAlpha(dir.path() / "a/generations/g2/metrics.csv"), g1_last, 0.15 * g1_last);
  EXPECT_NEAR(FirstRowAlpha(dir.path() / "b/generations/g2/metrics.csv"), reset.sac.initial_alpha,
              0.15 * reset.sac.initial_alpha);
}

TEST(League, TheScriptedPilotJoinsGenerationZeroOnlyWhenAsked) {
  counterswarm::testing::TempDir dir;
  LeagueConfig with = Tiny(1);
  with.league.scripted_opponent = true;
  RunLeague(with, dir.path() / "with", false, "test", false);
  RunLeague(Tiny(1), dir.path() / "without", false, "test", false);
  auto sum = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); };
  const fs::path g1 = "generations/g1/metrics.csv";
  const double episodes = sum(Column(dir.path() / "with" / g1, "row_episodes"));
  const double scripted = sum(Column(dir.path() / "with" / g1, "scripted_episodes"));
  ASSERT_GE(episodes, 10);
  // Generation 1's only opponents are generation 0's: random or scripted, equally often.
  EXPECT_GT(scripted, 0.2 * episodes);
  EXPECT_LT(scripted, 0.8 * episodes);
  EXPECT_EQ(sum(Column(dir.path() / "without" / g1, "scripted_episodes")), 0.0);
}

// league.final_lr_fraction: the rates fall linearly over each generation and start again
// at full rate in the next; the default keeps them constant.
TEST(League, TheLearningRatesFallOverEachGenerationToTheFinalFraction) {
  counterswarm::testing::TempDir dir;
  LeagueConfig annealed = Tiny(2);
  annealed.league.final_lr_fraction = 0.2;
  annealed.league.metrics_every_episodes = 2;
  RunLeague(annealed, dir.path() / "annealed", false, "test", false);
  RunLeague(Tiny(1), dir.path() / "constant", false, "test", false);
  for (const char* g : {"g1", "g2"}) {
    const fs::path metrics = dir.path() / "annealed/generations" / g / "metrics.csv";
    const auto scale = Column(metrics, "lr_scale");
    const auto steps = Column(metrics, "env_steps");
    ASSERT_GE(scale.size(), 3u) << g;
    EXPECT_GT(scale.front(), 0.5) << g;
    for (size_t i = 0; i < scale.size(); ++i) {
      // The scale of a row's last tick, taken before that tick: env_steps − num_envs (4).
      EXPECT_NEAR(scale[i], 1.0 - 0.8 * (steps[i] - 4) / 3000.0, 1e-6) << g << " row " << i;
    }
    EXPECT_LT(scale.back(), 0.25) << g;
  }
  for (double s : Column(dir.path() / "constant/generations/g1/metrics.csv", "lr_scale")) {
    EXPECT_EQ(s, 1.0);
  }
}

// A kill after the last checkpoint of a generation but before it was frozen: --resume
// continues from latest.ckpt (no metrics row twice) and freezes the same networks.
TEST(League, ResumesAGenerationKilledBeforeItWasFrozen) {
  counterswarm::testing::TempDir dir;
  const fs::path out = dir.path() / "league";
  RunLeague(Tiny(1), out, false, "test", false);
  const std::string policy = io::ReadFile(out / "generations/g1/policy.ckpt");
  const std::string metrics = io::ReadFile(out / "generations/g1/metrics.csv");
  fs::remove(out / "generations/g1/policy.ckpt");
  io::AtomicWriteFile(out / "league.json",
                      R"({"format": "counterswarm-league", "version": 1, "generations": 1, "pool": []})");
  RunLeague(Tiny(1), out, /*resume=*/true, "test", false);
  EXPECT_EQ(io::ReadFile(out / "generations/g1/metrics.csv"), metrics);
  const io::Checkpoint a = io::ParseCheckpoint(policy, "a", "sac");
  const io::Checkpoint b = io::ReadCheckpoint(out / "generations/g1/policy.ckpt", "sac");
  EXPECT_EQ(a.Get("sac", "a"), b.Get("sac", "b"));
  ASSERT_EQ(ReadPool(out).size(), 1u);
}

TEST(League, BadConfigsAreRefusedBeforeTraining) {
  counterswarm::testing::TempDir dir;
  LeagueConfig c = Tiny(1);
  c.league.delta = 1.5;
  EXPECT_NE(testing::ErrorOf([&] { RunLeague(c, dir.path() / "a", false, "t", false); })
                .find("league.delta must be in [0, 1]"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "a" / "league.json"));
  c = Tiny(1);
  c.env.generations.clear();
  EXPECT_THROW(RunLeague(c, dir.path() / "b", false, "t", false), Error);
  EXPECT_FALSE(fs::exists(dir.path() / "b" / "league.json"));
  c = Tiny(1);
  c.league.final_lr_fraction = -0.5;
  EXPECT_NE(testing::ErrorOf([&] { RunLeague(c, dir.path() / "e", false, "t", false); })
                .find("league.final_lr_fraction must be in [0, 1], got -0.5"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "e" / "league.json"));
  c = Tiny(1);
  c.env.aim_shaping.scale = 5.0;
  c.env.aim_shaping.gamma = 0.95;  // sac.gamma = 0.99
  EXPECT_NE(testing::ErrorOf([&] { RunLeague(c, dir.path() / "d", false, "t", false); })
                .find("env.aim_shaping.gamma (0.95) must equal sac.gamma (0.99)"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "d" / "league.json"));
  const std::string e = testing::ErrorOf(
      [] { config::FromString<LeagueConfig>("[league]\ngenerashuns = 3\n", "d.toml"); });
  EXPECT_NE(e.find("league.generashuns"), std::string::npos) << e;
  EXPECT_NE(testing::ErrorOf([&] { RunLeague(Tiny(1), dir.path() / "c", true, "t", false); })
                .find("holds no league"),
            std::string::npos);
}

TEST(Tournament, TheSetpointFieldChangesNothingForThePilotAndTheRandomActor) {
  // Neither reads the 4 extra numbers of obs.setpoints: the same seeded games, episode for
  // episode (a pilot that took the 20-number rows as 16-number ones would fly blind).
  env::dogfight::DogfightConfig plain, wide;
  wide.obs.setpoints = true;
  TournamentOptions o;
  o.episodes_per_pair = 6;
  o.bootstrap = 10;
  auto run = [&](const env::dogfight::DogfightConfig& env) {
    auto random = MakeRandomPlayer();
    auto scripted = MakeScriptedPlayer(env);
    return RunTournament({random.get(), scripted.get()}, {{}, {0}}, env, o);
  };
  const TournamentResult a = run(plain), b = run(wide);
  EXPECT_EQ(a.wins, b.wins);
  EXPECT_EQ(a.draws, b.draws);
  EXPECT_EQ(a.cases, b.cases);
  EXPECT_GT(b.wins[1][0], 3) << "the pilot still beats random";
}

TEST(Tournament, CountsEveryEpisodeRanksTheScriptedPilotAboveRandomAndIsSeeded) {
  env::dogfight::DogfightConfig env;
  auto random = MakeRandomPlayer();
  auto random2 = MakeRandomPlayer("random2");
  auto scripted = MakeScriptedPlayer(env);
  TournamentOptions o;
  o.episodes_per_pair = 10;
  o.bootstrap = 50;
  const std::vector<Player*> players = {random.get(), random2.get(), scripted.get()};
  const std::vector<std::vector<int>> past = {{}, {0}, {0, 1}};
  const TournamentResult r = RunTournament(players, past, env, o);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i == j) continue;
      EXPECT_EQ(r.wins[i][j] + r.losses[i][j] + r.draws[i][j], 10);
      int64_t cases = 0;
      for (auto c : r.cases[i][j]) cases += c;
      EXPECT_EQ(cases, 10);
    }
  }
  EXPECT_EQ(r.elo[0], 0.0) << "anchored at the random actor";
  EXPECT_GT(r.elo[2], r.elo[1] + 100) << "the scripted pilot is stronger than random";
  EXPECT_LE(r.elo_low[2], r.elo[2]);
  EXPECT_GE(r.elo_high[2], r.elo[2]);
  // Training rules: draws count as the trainer's, so only the trainee-seat wins count.
  EXPECT_DOUBLE_EQ(r.vs_past_win_rate[2], (r.wins[2][0] / 10.0 + r.wins[2][1] / 10.0) / 2);
  EXPECT_DOUBLE_EQ(r.vs_past_win_rate[1], r.wins[1][0] / 10.0);
  EXPECT_TRUE(std::isnan(r.vs_past_win_rate[0]));
  // The score against the field counts both seats: the pilot's wins as the trainer are
  // random's losses as the trainee.
  const double pilot = (r.wins[2][0] + r.wins[2][1] + r.losses[0][2] + r.losses[1][2] +
                        0.5 * (r.draws[2][0] + r.draws[2][1] + r.draws[0][2] + r.draws[1][2])) /
                       40.0;
  EXPECT_DOUBLE_EQ(r.score[2], pilot);
  EXPECT_DOUBLE_EQ(r.ToJson()["players"][2]["score"].get<double>(), pilot);
  EXPECT_NE(r.PlayersCsv().find(fmt::format("scripted,{:.1f},", r.elo[2])), std::string::npos);
  EXPECT_NE(r.PlayersCsv().find(fmt::format("{:.4f}", pilot)), std::string::npos);
  const TournamentResult again = RunTournament(players, past, env, o);
  EXPECT_EQ(again.wins, r.wins);
  EXPECT_EQ(again.elo, r.elo);
  EXPECT_NE(r.PairsCsv().find("scripted,random,10,"), std::string::npos);
  EXPECT_NE(testing::ErrorOf([&] {
              TournamentOptions odd = o;
              odd.episodes_per_pair = 3;
              RunTournament(players, past, env, odd);
            }).find("even"),
            std::string::npos);
}

TEST(Succession, PlaysEachGenerationAgainstItsPredecessorInItsOwnArena) {
  // "g1" = a random actor, "g2" = the scripted pilot; generation 0 = the random actor.
  env::dogfight::DogfightConfig env;
  env.generations = env::dogfight::ThesisGenerations();
  auto random = MakeRandomPlayer();
  auto g1 = MakeRandomPlayer("g1");
  auto g2 = MakeScriptedPlayer(env);
  const std::vector<Player*> players = {random.get(), g1.get(), g2.get()};
  const std::vector<int> generation = {0, 1, 2};
  const std::vector<std::vector<int>> past = {{}, {0}, {0, 1}};
  TournamentOptions o;
  o.episodes_per_pair = 10;
  o.generation = 5;  // ignored: every row plays in its own generation's arena
  const SuccessionResult r = RunSuccession(players, generation, past, env, o);
  ASSERT_EQ(r.rows.size(), 1u) << "only generation 2 has a predecessor";
  const SuccessionRow& w = r.rows[0];
  EXPECT_EQ(w.player, g2->name());
  EXPECT_EQ(w.predecessor, "g1");
  EXPECT_EQ(w.generation, 2);
  EXPECT_EQ(w.wins + w.losses + w.draws, 20) << "both seats";
  EXPECT_GT(w.score, 0.6) << "the scripted pilot beats a random actor";
  EXPECT_GT(w.interdictions, 0);
  EXPECT_GE(w.vs_past_win_rate, 0.0);
  EXPECT_LE(w.vs_past_win_rate, 1.0);
  EXPECT_NE(r.Csv().find("scripted,g1,2,10,"), std::string::npos) << r.Csv();
  EXPECT_EQ(RunSuccession(players, generation, past, env, o).Csv(), r.Csv()) << "seeded";

  // Generation 2's arena is what decides: there no drone can be interdicted.
  env.generations[1].health = 1000000;
  const SuccessionResult unkillable = RunSuccession(players, generation, past, env, o);
  ASSERT_EQ(unkillable.rows.size(), 1u);
  EXPECT_EQ(unkillable.rows[0].interdictions, 0);

  EXPECT_NE(testing::ErrorOf([&] {
              RunSuccession(players, {0, 1}, past, env, o);
            }).find("one generation"),
            std::string::npos);
}

// Test players: one that holds its set-points (hovers at its spawn) and one that
// accelerates straight away from its opponent (world-frame observations: own position at
// [0:3], the opponent's at [8:11], both on one scale).
class FixedPlayer : public Player {
 public:
  explicit FixedPlayer(bool flee) : flee_(flee), name_(flee ? "flee" : "hover") {}
  const std::string& name() const override { return name_; }
  void Act(std::span<const float> obs, int64_t n, Rng&, std::span<float> actions) override {
    const int64_t od = static_cast<int64_t>(obs.size()) / n;
    for (int64_t i = 0; i < n; ++i) {
      const float* o = &obs[i * od];
      Eigen::Vector3f away(o[0] - o[8], o[1] - o[9], o[2] - o[10]);
      if (away.norm() > 0) away.normalize();
      for (int k = 0; k < 3; ++k) actions[i * 4 + k] = flee_ ? away[k] : 0.f;
      actions[i * 4 + 3] = 0.f;
    }
  }

 private:
  bool flee_;
  std::string name_;
};

TEST(Tournament, EvasiveRangeCountsOnlyDronesThatMoveAwayWhileAimedAt) {
  env::dogfight::DogfightConfig env;
  auto scripted = MakeScriptedPlayer(env);
  FixedPlayer hover(false), flee(true);
  // The pilot turns its cone onto the hovering drone, which never moves away.
  const MatchStats still = PlayMatch(hover, *scripted, env, 4, 5);
  EXPECT_EQ(still.trainee_evasions, 0);
  // A drone that flees from the pilot's approach starts evading inside its aim, at a
  // separation near the spawn gap (25 m, cubes of 20 m).
  const MatchStats fled = PlayMatch(flee, *scripted, env, 4, 5);
  ASSERT_GE(fled.trainee_evasions, 1);
  const double range = fled.trainee_evasion_range / fled.trainee_evasions;
  EXPECT_GT(range, 5.0);
  EXPECT_LT(range, 60.0);
}

}  // namespace
}  // namespace counterswarm::rl::league
