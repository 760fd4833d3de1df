#include "counterswarm/io/replay.h"

#include <fstream>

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

TEST(Replay, LoadRejectsNonJson) {
  testing::TempDir dir;
  dir.Write("x.json", "{not json");
  EXPECT_THROW(LoadReplay(dir.path() / "x.json"), Error);
}

}  // namespace
}  // namespace counterswarm::io
