// A small, dependency-free SVG line-plot writer for benchmark figures and learning curves.
//
//   io::PlotOptions o;  o.title = "Residual vs N";  o.log_y = true;
//   std::string svg = io::LinePlotSvg({{"full", xs, ys}, {"disk:3", xs, ys3}}, o);
//   io::AtomicWriteFile("plot.svg", svg);
//
// One polyline with point markers per series, a legend, axis labels and ticks (1-2-5 steps
// on linear axes, decades on log axes). Non-finite points (and non-positive ones on a log
// axis) are skipped and break the line, so gaps stay visible instead of being bridged.
#pragma once

#include <string>
#include <vector>

namespace counterswarm::io {

/// One curve: y[i] at x[i] (equal lengths).
struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
};

/// Figure layout and axes.
struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  bool log_y = false;
  int width = 720;   // px
  int height = 450;  // px
};

/// `s` with & < > " replaced by their entities: text for SVG/XML or HTML (svg_plot, the
/// report page's title).
std::string XmlEscape(const std::string& s);

/// The figure as a standalone SVG document. Throws Error when a series' x and y differ in
/// length.
std::string LinePlotSvg(const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace counterswarm::io
