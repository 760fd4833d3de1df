#include "counterswarm/env/perimeter/perimeter_replay.h"

#include <gtest/gtest.h>

#include "counterswarm/io/replay.h"
#include "support/temp_dir.h"

namespace counterswarm::env::perimeter {
namespace {

// Every defender flies at the nearest live attacker (enough to produce interdictions).
void Chase(const PerimeterArena& a, float* actions) {
  for (int i = 0; i < a.num_defenders(); ++i) {
    float best = INFINITY, tx = 0, ty = 0;
    for (int j = 0; j < a.num_attackers(); ++j) {
      if (!a.attacker_alive()[j]) continue;
      const float dx = a.attacker_x()[j] - a.defender_x()[i], dy = a.attacker_y()[j] - a.defender_y()[i];
      if (dx * dx + dy * dy < best) {
        best = dx * dx + dy * dy;
        tx = dx;
        ty = dy;
      }
    }
    actions[2 * i] = tx * 100.f;
    actions[2 * i + 1] = ty * 100.f;
  }
}

TEST(PerimeterReplay, RecordsAValidReplay) {
  testing::TempDir dir;
  PerimeterConfig c;
  c.num_defenders = 4;
  c.num_attackers = 3;
  const auto path = dir.path() / "ep.json";
  const EpisodeStats s = RecordPerimeterReplay(c, 12, Chase, path);
  const io::Replay r = io::LoadReplay(path);
  EXPECT_EQ(r.env, "perimeter");
  EXPECT_EQ(r.seed, 12u);
  EXPECT_DOUBLE_EQ(r.dt, c.dt_s);
  ASSERT_EQ(r.agents.size(), 7u);
  EXPECT_EQ(r.agents[0].team, 0);
  EXPECT_EQ(r.agents[0].kind, "defender");
  EXPECT_EQ(r.agents[4].team, 1);
  EXPECT_EQ(r.agents[4].kind, "attacker");
  EXPECT_EQ(r.channels.at("position"), 2);
  EXPECT_EQ(r.channels.at("alive"), 1);
  EXPECT_EQ(r.num_frames(), s.length + 1);  // spawn frame + one per tick
  int events = 0;
  for (const auto& f : r.events)
    for (const auto& e : f) {
      EXPECT_EQ(e["type"], "interdiction");
      EXPECT_TRUE(e.contains("defender") && e.contains("attacker"));
      ++events;
    }
  EXPECT_EQ(events, s.extra[kInterdictionsStat]);
  EXPECT_GT(events, 0);
  const std::string result = r.outcome["result"];
  EXPECT_EQ(result, s.win ? "win" : (s.loss ? "loss" : "truncated"));
  EXPECT_DOUBLE_EQ(r.scene["region_radius_m"], c.region_radius_m);
  EXPECT_EQ(r.scene["attacker_spawn_center"].size(), 2u);
  EXPECT_EQ(r.config["num_defenders"], 4);
  // Attackers that were interdicted are dead in the last frame.
  const auto& alive = r.frames.at("alive").back();
  int dead = 0;
  for (int j = 0; j < 3; ++j) dead += alive[4 + j] == 0.0;
  EXPECT_EQ(dead, s.extra[kInterdictionsStat]);
  // Same seed → same episode.
  const EpisodeStats again = RecordPerimeterReplay(c, 12, Chase, dir.path() / "b.json");
  EXPECT_EQ(again.length, s.length);
  EXPECT_EQ(again.team_reward, s.team_reward);
}

TEST(PerimeterReplay, RejectsAnEmptyPolicy) {
  testing::TempDir dir;
  EXPECT_THROW(RecordPerimeterReplay(PerimeterConfig{}, 1, PerimeterPolicy{}, dir.path() / "x.json"),
               Error);
}

}  // namespace
}  // namespace counterswarm::env::perimeter
