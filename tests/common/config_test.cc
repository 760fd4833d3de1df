#include "counterswarm/common/config.h"

#include <gtest/gtest.h>

#include "support/error_of.h"

namespace counterswarm::config {
namespace {

struct Inner {
  double tau_s = 0.005;
  std::array<double, 3> wind{0, 0, 0};
  template <class V> void Visit(V& v) { v("tau_s", tau_s); v("wind", wind); }
  void Validate() const {}
};
struct Item {
  std::string name = "a";
  template <class V> void Visit(V& v) { v("name", name); }
};
struct Outer {
  int count = 3;
  bool flag = false;
  std::string mode = "x";
  uint64_t seed = 1;
  Inner inner;
  std::vector<Item> items;
  template <class V> void Visit(V& v) {
    v("count", count); v("flag", flag); v("mode", mode); v("seed", seed);
    v.Section("inner", inner); v.List("items", items);
  }
  void Validate() const { ThrowUnless(count > 0, "count must be > 0, got {}", count); }
};

std::string ErrorOf(std::string_view text) {
  return testing::ErrorOf([&] { FromString<Outer>(text, "cfg.toml"); });
}

TEST(Config, DefaultsWhenEmpty) {
  const Outer o = FromString<Outer>("");
  EXPECT_EQ(o.count, 3);
  EXPECT_DOUBLE_EQ(o.inner.tau_s, 0.005);
}

TEST(Config, ReadsNestedAndLists) {
  const Outer o = FromString<Outer>(
      "count = 5\nflag = true\n[inner]\ntau_s = 2\nwind = [1, 2.5, 3]\n[[items]]\nname = 'b'\n");
  EXPECT_EQ(o.count, 5);
  EXPECT_TRUE(o.flag);
  EXPECT_DOUBLE_EQ(o.inner.tau_s, 2.0);
  EXPECT_DOUBLE_EQ(o.inner.wind[1], 2.5);
  ASSERT_EQ(o.items.size(), 1u);
  EXPECT_EQ(o.items[0].name, "b");
}

TEST(Config, UnknownKeyNamesFileLineAndKey) {
  const std::string e = ErrorOf("count = 5\n[inner]\ntau = 1\n");
  EXPECT_NE(e.find("cfg.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("inner.tau"), std::string::npos) << e;
  EXPECT_NE(e.find("tau_s"), std::string::npos) << e;  // lists what was expected
}

TEST(Config, WrongTypeNamesKey) {
  const std::string e = ErrorOf("\n\ncount = 'five'\n");
  EXPECT_NE(e.find("cfg.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("'count' must be an integer"), std::string::npos) << e;
}

TEST(Config, SyntaxErrorHasLine) {
  const std::string e = ErrorOf("count = 5\nflag = = true\n");
  EXPECT_NE(e.find("cfg.toml:2"), std::string::npos) << e;
}

TEST(Config, ValidateRuns) {
  EXPECT_NE(ErrorOf("count = 0").find("count must be > 0"), std::string::npos);
}

TEST(Config, NegativeUnsignedRejected) {
  EXPECT_NE(ErrorOf("seed = -1").find("'seed' must be >= 0"), std::string::npos);
}

TEST(Config, OverridesAndRoundTrip) {
  toml::table t;
  ApplyOverride(&t, "inner.tau_s=0.25");
  ApplyOverride(&t, "mode=fast");  // bare word -> string
  ApplyOverride(&t, "count = 7");
  const Outer o = FromTable<Outer>(t, "--set");
  EXPECT_DOUBLE_EQ(o.inner.tau_s, 0.25);
  EXPECT_EQ(o.mode, "fast");
  EXPECT_EQ(o.count, 7);
  const Outer back = FromString<Outer>(ToTomlString(o));
  EXPECT_EQ(back.count, 7);
  EXPECT_EQ(back.mode, "fast");
  EXPECT_DOUBLE_EQ(back.inner.tau_s, 0.25);
  EXPECT_THROW(ApplyOverride(&t, "novalue"), Error);
}

}  // namespace
}  // namespace counterswarm::config
