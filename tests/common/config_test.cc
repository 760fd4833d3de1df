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

struct Numbers {
  double tenth = 0.1, odd = 40.046, small = 1e-5, whole = 3.0, big = 1e21;
  float single = 0.1f;
  std::vector<double> list{0.2, 0.3};
  template <class V> void Visit(V& v) {
    v("tenth", tenth); v("odd", odd); v("small", small); v("whole", whole); v("big", big);
    v("single", single); v("list", list);
  }
  void Validate() const {}
};

// Written configs carry the shortest text that reads back to the same number: no
// 0.10000000000000001 in a run's config.toml.
TEST(Config, WritesShortestFloatsThatReadBackExactly) {
  const std::string text = ToTomlString(Numbers{});
  for (const char* line : {"tenth = 0.1\n", "odd = 40.046\n", "small = 1e-05\n",
                           "whole = 3.0\n", "big = 1e+21\n", "single = 0.1\n",
                           "list = [ 0.2, 0.3 ]\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line << " not in:\n" << text;
  }
  const Numbers back = FromString<Numbers>(text);
  EXPECT_EQ(back.tenth, 0.1);
  EXPECT_EQ(back.odd, 40.046);
  EXPECT_EQ(back.single, 0.1f);
  EXPECT_EQ(back.list, (std::vector<double>{0.2, 0.3}));
  // Awkward values (sums with rounding error, tiny, huge, many digits) round-trip bit-exactly.
  Numbers n;
  for (double x : {0.1 + 0.2, 1.0 / 3.0, 5e-324, 1.7976931348623157e308, -2.5e-8, 123456.789}) {
    n.odd = x;
    EXPECT_EQ(FromString<Numbers>(ToTomlString(n)).odd, x) << ToTomlString(n);
  }
}

}  // namespace
}  // namespace counterswarm::config
