#include "counterswarm/io/replay.h"

#include <cstdint>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "support/error_of.h"
#include "support/temp_dir.h"

namespace counterswarm::io {
namespace {

ReplayWriter TwoAgentReplay() {
  ReplayWriter w("fly", 0.02, 7, {{0, 0, "quadrotor", 0.2}, {1, 1, "quadrotor", 0.2}});
  w.AddChannel("position", 3);
  w.AddChannel("alive", 1);
  for (int f = 0; f < 3; ++f) {
    w.BeginFrame(f * 0.02);
    const double p[6] = {1.0 * f, 0, 0, 0, 1.0 * f, 0};
    const double alive[2] = {1, f < 2 ? 1.0 : 0.0};
    w.Set("position", p);
    w.Set("alive", alive);
    if (f == 2) w.AddEvent({{"type", "crash"}, {"agent", 1}, {"impact_speed", 3.5}});
  }
  w.SetOutcome({{"crashes", 1}});
  return w;
}

TEST(Replay, RoundTrip) {
  testing::TempDir dir;
  TwoAgentReplay().Save(dir.path() / "r.json");
  const Replay r = LoadReplay(dir.path() / "r.json");
  EXPECT_EQ(r.env, "fly");
  EXPECT_EQ(r.seed, 7u);
  EXPECT_EQ(r.num_frames(), 3);
  EXPECT_EQ(r.agents.size(), 2u);
  EXPECT_DOUBLE_EQ(r.frames.at("position")[2][4], 2.0);
  EXPECT_EQ(r.events[2][0]["type"], "crash");
  EXPECT_EQ(r.outcome["crashes"], 1);
}

TEST(Replay, WriterRejectsWrongLengths) {
  ReplayWriter w("fly", 0.02, 1, {{0, 0, "quadrotor", 0.2}});
  w.AddChannel("position", 3);
  w.BeginFrame(0);
  const double two[2] = {0, 0};
  EXPECT_THROW(w.Set("position", two), Error);
  EXPECT_THROW(w.Set("velocity", two), Error);
  EXPECT_THROW(w.AddEvent({{"no_type", 1}}), Error);
}

std::string ErrorOf(const nlohmann::json& j) {
  return testing::ErrorOf([&] { ReplayFromJson(j); });
}

TEST(Replay, ReaderRejectsBadInput) {
  const nlohmann::json good = TwoAgentReplay().replay().ToJson();
  EXPECT_EQ(ErrorOf(good), "");
  auto bad = good;
  bad["format"] = "other";
  EXPECT_NE(ErrorOf(bad).find("format"), std::string::npos);
  bad = good;
  bad["version"] = "2.0";
  EXPECT_NE(ErrorOf(bad).find("newer"), std::string::npos);
  bad = good;
  bad["frames"]["position"][1].erase(0);
  EXPECT_NE(ErrorOf(bad).find("frame 1 has 5 values, expected 6"), std::string::npos);
  bad = good;
  bad["frames"]["count"] = 4;
  EXPECT_NE(ErrorOf(bad).find("frames.count"), std::string::npos);
  bad = good;
  bad["agents"][0].erase("kind");
  EXPECT_NE(ErrorOf(bad).find("kind"), std::string::npos);
  EXPECT_NE(ErrorOf(nlohmann::json::array()).find("object"), std::string::npos);
}

// 1.2's optional links: who heard whom, per frame and agent.
ReplayWriter LinkedReplay() {
  ReplayWriter w("formation", 1.0, 3, {{0, 0, "agent", 0.1}, {1, 0, "agent", 0.1},
                                      {2, 0, "agent", 0.1}});
  w.AddChannel("position", 3);
  const std::vector<std::vector<std::vector<int32_t>>> heard = {{{}, {}, {}},
                                                                {{1, 2}, {0}, {}}};
  for (int f = 0; f < 2; ++f) {
    w.BeginFrame(f);
    const double p[9] = {0, 0, 0, 1, 0, 0, 2, 0, 0};
    w.Set("position", p);
    w.SetLinks(heard[f]);
  }
  return w;
}

TEST(Replay, LinksRoundTripAsVersion12) {
  testing::TempDir dir;
  LinkedReplay().Save(dir.path() / "r.json");
  const Replay r = LoadReplay(dir.path() / "r.json");
  ASSERT_EQ(r.links.size(), 2u);
  EXPECT_EQ(r.links[1][0], (std::vector<int32_t>{1, 2}));
  EXPECT_EQ(r.links[1][1], (std::vector<int32_t>{0}));
  EXPECT_TRUE(r.links[0][2].empty());
  EXPECT_EQ(r.ToJson()["version"], "1.2");
  // Without links: still written as 1.1, and read with no links.
  const nlohmann::json plain = TwoAgentReplay().replay().ToJson();
  EXPECT_EQ(plain["version"], "1.1");
  EXPECT_FALSE(plain.contains("links"));
  EXPECT_TRUE(ReplayFromJson(plain).links.empty());
}

TEST(Replay, LinksAreChecked) {
  // Writer: one set per frame, from the first; one list per agent; indices of agents.
  ReplayWriter w("formation", 1.0, 1, {{0, 0, "agent", 0.1}, {1, 0, "agent", 0.1}});
  w.AddChannel("position", 3);
  EXPECT_THROW(w.SetLinks({{}, {}}), Error);  // before BeginFrame
  const double p[6] = {0, 0, 0, 1, 0, 0};
  w.BeginFrame(0);
  w.Set("position", p);
  EXPECT_THROW(w.SetLinks({{1}}), Error);
  EXPECT_THROW(w.SetLinks({{2}, {}}), Error);
  EXPECT_THROW(w.SetLinks({{-1}, {}}), Error);
  w.SetLinks({{1}, {0}});
  EXPECT_THROW(w.SetLinks({{1}, {0}}), Error);  // twice in a frame
  w.BeginFrame(1);
  w.Set("position", p);
  testing::TempDir dir;
  EXPECT_THROW(w.Save(dir.path() / "r.json"), Error);  // frame 1 has none
  // Reader: one entry per frame, one array per agent, agent indices.
  const nlohmann::json good = LinkedReplay().replay().ToJson();
  EXPECT_EQ(ErrorOf(good), "");
  auto bad = good;
  bad["links"].erase(1);
  EXPECT_NE(ErrorOf(bad).find("'links' must be an array with one entry per frame (2)"),
            std::string::npos);
  bad = good;
  bad["links"][1].erase(2);
  EXPECT_NE(ErrorOf(bad).find("links frame 1 must hold one array of senders per agent (3)"),
            std::string::npos);
  bad = good;
  bad["links"][1][0][1] = 3;
  EXPECT_NE(ErrorOf(bad).find("links frame 1 agent 0: 3 is no agent index (0..2)"),
            std::string::npos);
  bad = good;
  bad["links"][1][1] = 0;
  EXPECT_NE(ErrorOf(bad).find("links frame 1 agent 1: expected an array"), std::string::npos);
}

TEST(Replay, LoadRejectsNonJson) {
  testing::TempDir dir;
  dir.Write("x.json", "{not json");
  EXPECT_THROW(LoadReplay(dir.path() / "x.json"), Error);
}

}  // namespace
}  // namespace counterswarm::io
