#include "counterswarm/io/svg_plot.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"

namespace counterswarm::io {
namespace {

int Count(const std::string& s, const std::string& what) {
  int n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(SvgPlot, SeriesMarkersLegendAndGaps) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PlotOptions o;
  o.title = "Residual <vs> N";
  o.x_label = "agents";
  o.y_label = "residual";
  o.log_y = true;
  const std::string svg = LinePlotSvg(
      {{"full", {25, 50, 100}, {1e-5, 2e-5, 4e-5}},
       {"disk:3 & co", {25, 50, 100}, {10, nan, 1000}},
       {"zero on log axis", {25, 50}, {0.0, 1.0}}},
      o);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(Count(svg, "<circle"), 3 + 2 + 1);  // NaN and y = 0 (log axis) are skipped
  EXPECT_EQ(Count(svg, "<path"), 3);
  // The NaN breaks disk:3's line into two pieces (two "M" moves).
  const size_t p = svg.find("<path", svg.find("<path") + 1);
  const std::string d = svg.substr(p, svg.find("/>", p) - p);
  EXPECT_EQ(Count(d, "M"), 2);
  EXPECT_NE(svg.find("Residual &lt;vs&gt; N"), std::string::npos);
  EXPECT_NE(svg.find("disk:3 &amp; co"), std::string::npos);
  EXPECT_NE(svg.find(">1e-5<"), std::string::npos);  // decade ticks
}

TEST(SvgPlot, LinearTicksAndDegenerateRanges) {
  PlotOptions o;
  const std::string svg = LinePlotSvg({{"flat", {1, 2, 3}, {5, 5, 5}}}, o);
  EXPECT_EQ(Count(svg, "<circle"), 3);
  EXPECT_NO_THROW(LinePlotSvg({}, o));
  EXPECT_NO_THROW(LinePlotSvg({{"empty", {}, {}}}, o));
  const std::string lin = LinePlotSvg({{"a", {0, 300}, {0, 500}}}, o);
  EXPECT_NE(lin.find(">100<"), std::string::npos);
  EXPECT_NE(lin.find(">200<"), std::string::npos);
}

TEST(SvgPlot, MismatchedLengthsAreAnError) {
  EXPECT_THROW(LinePlotSvg({{"bad", {1, 2}, {1}}}, PlotOptions{}), Error);
}

}  // namespace
}  // namespace counterswarm::io
