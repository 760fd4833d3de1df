#include "counterswarm/env/core/env_spec.h"

#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"

namespace counterswarm::env {
namespace {

EnvSpec Valid() {
  EnvSpec s;
  s.name = "toy";
  s.description = "a toy";
  s.agents_per_env = 2;
  s.teams = {"blue"};
  s.team_of = {0, 0};
  s.obs = {{"self", FieldKind::kVector, {3}, {-1, -1, 0}, {1, 1, 5}, "m", "own state", "", ""},
           {"others", FieldKind::kSet, {4, 2}, {}, {}, "m", "others", "others_mask", "opponents"},
           {"others_mask", FieldKind::kMask, {4}, {0}, {1}, "1", "present", "", ""}};
  s.action = {2, {-1, -1}, {1, 1}, "1", "a push"};
  s.dt_s = 0.1;
  s.max_ticks = 10;
  return s;
}

std::string ErrorOf(const EnvSpec& s) {
  try {
    s.Validate();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(EnvSpec, SizesAndLookup) {
  const EnvSpec s = Valid();
  EXPECT_NO_THROW(s.Validate());
  EXPECT_EQ(s.obs[0].size(), 3);
  EXPECT_EQ(s.obs[1].size(), 8);
  EXPECT_EQ(s.obs[1].slots(), 4);
  EXPECT_EQ(s.obs[1].feature_dim(), 2);
  EXPECT_EQ(s.obs_numbers(), 3 + 8 + 4);
  EXPECT_EQ(s.FieldIndex("others_mask"), 2);
  EXPECT_EQ(s.FindField("nope"), -1);
  try {
    s.FieldIndex("nope");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no observation field 'nope' (fields: self, others, "
                                         "others_mask)"),
              std::string::npos)
        << e.what();
  }
}

TEST(EnvSpec, InconsistentSpecsAreRefusedWithTheReason) {
  EnvSpec s = Valid();
  s.obs[1].mask = "missing";
  EXPECT_NE(ErrorOf(s).find("names mask 'missing'"), std::string::npos) << ErrorOf(s);
  s = Valid();
  s.obs[2].shape = {3};
  EXPECT_NE(ErrorOf(s).find("must be a mask field of 4 slots"), std::string::npos);
  s = Valid();
  s.obs[0].low = {0};
  EXPECT_NE(ErrorOf(s).find("needs 0 or 3 bounds"), std::string::npos);
  s = Valid();
  s.obs[1].shape = {4};
  EXPECT_NE(ErrorOf(s).find("must have rank 2"), std::string::npos);
  s = Valid();
  s.team_of = {0};
  EXPECT_NE(ErrorOf(s).find("team_of has 1 entries for 2 agents"), std::string::npos);
  s = Valid();
  s.obs.push_back(s.obs[0]);
  EXPECT_NE(ErrorOf(s).find("declared twice"), std::string::npos);
  s = Valid();
  s.action.dim = 0;
  EXPECT_NE(ErrorOf(s).find("action dim must be >= 1"), std::string::npos);
}

TEST(EnvSpec, SameLayoutComparesShapesNotTexts) {
  EnvSpec a = Valid(), b = Valid();
  b.description = "other words";
  b.obs[0].low = {};
  b.obs[0].high = {};
  EXPECT_TRUE(a.SameLayout(b));
  b.obs[1].shape = {5, 2};
  EXPECT_FALSE(a.SameLayout(b));
}

TEST(EnvSpec, CardListsEveryFieldWithShapeBoundsAndUnit) {
  EnvSpec s = Valid();
  s.obs[1].low = {-std::numeric_limits<float>::infinity(), 0};
  s.obs[1].high = {std::numeric_limits<float>::infinity(), 2};
  s.rewards = "+1 per tick";
  s.terminations = "never";
  const std::string card = s.Card();
  EXPECT_NE(card.find("env toy"), std::string::npos) << card;
  EXPECT_NE(card.find("agents per env: 2   teams: blue (2 agents)"), std::string::npos) << card;
  EXPECT_NE(card.find("15 numbers"), std::string::npos) << card;
  EXPECT_NE(card.find("self         vector 3         [-1, 1] [-1, 1] [0, 5]"), std::string::npos)
      << card;
  EXPECT_NE(card.find("others       set    4 x 2     [-inf, inf] [0, 2]"), std::string::npos)
      << card;
  EXPECT_NE(card.find("[opponents; mask others_mask]"), std::string::npos) << card;
  EXPECT_NE(card.find("float32 x 2   bounds [-1, 1]"), std::string::npos) << card;
  EXPECT_NE(card.find("+1 per tick"), std::string::npos) << card;
}

}  // namespace
}  // namespace counterswarm::env
