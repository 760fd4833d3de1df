#include "counterswarm/io/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "counterswarm/common/check.h"

namespace counterswarm::io {

namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};


struct Axis {
  bool log = false;
  double lo = 0, hi = 1;  // in transformed units (log10 when log)
  double T(double v) const { return log ? std::log10(v) : v; }
  bool Valid(double v) const { return std::isfinite(v) && (!log || v > 0); }
};

// Expands [lo, hi] to a non-empty range.
void Pad(Axis* a) {
  if (!(a->hi > a->lo)) {
    const double c = a->lo;
    const double w = a->log ? 0.5 : (c == 0 ? 1.0 : std::abs(c) * 0.1);
    a->lo = c - w;
    a->hi = c + w;
  }
}

// Tick positions in transformed units, with their labels.
std::vector<std::pair<double, std::string>> Ticks(const Axis& a) {
  std::vector<std::pair<double, std::string>> out;
  if (a.log) {
    const int d0 = static_cast<int>(std::floor(a.lo)), d1 = static_cast<int>(std::ceil(a.hi));
    const int step = std::max(1, (d1 - d0) / 8);
    for (int d = d0; d <= d1; d += step) {
      if (d < a.lo - 1e-9 || d > a.hi + 1e-9) continue;
      out.emplace_back(d, d >= 0 && d <= 4 ? fmt::format("{}", std::pow(10.0, d))
                                          : fmt::format("1e{}", d));
    }
    return out;
  }
  const double span = a.hi - a.lo;
  const double raw = span / 6.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  for (double v = std::ceil(a.lo / step) * step; v <= a.hi + 1e-9 * span; v += step) {
    const double r = std::abs(v) < 1e-12 * span ? 0.0 : v;
    out.emplace_back(r, fmt::format("{:g}", r));
  }
  return out;
}

}  // namespace

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string LinePlotSvg(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  for (const auto& s : series) {
    ThrowUnless(s.x.size() == s.y.size(), "plot series '{}': {} x values but {} y values", s.name,
                s.x.size(), s.y.size());
  }
  Axis ax, ay;
  ax.log = o.log_x;
  ay.log = o.log_y;
  ax.lo = ay.lo = std::numeric_limits<double>::infinity();
  ax.hi = ay.hi = -std::numeric_limits<double>::infinity();
  for (const auto& s : series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!ax.Valid(s.x[i]) || !ay.Valid(s.y[i])) continue;
      ax.lo = std::min(ax.lo, ax.T(s.x[i]));
      ax.hi = std::max(ax.hi, ax.T(s.x[i]));
      ay.lo = std::min(ay.lo, ay.T(s.y[i]));
      ay.hi = std::max(ay.hi, ay.T(s.y[i]));
    }
  }
  if (!std::isfinite(ax.lo)) ax.lo = ax.hi = ax.log ? 0 : 0;
  if (!std::isfinite(ay.lo)) ay.lo = ay.hi = ay.log ? 0 : 0;
  Pad(&ax);
  Pad(&ay);
  if (ay.log) {  // whole decades look cleaner
    ay.lo = std::floor(ay.lo);
    ay.hi = std::ceil(ay.hi);
    Pad(&ay);
  } else {  // a little headroom
    const double m = 0.05 * (ay.hi - ay.lo);
    ay.lo -= m;
    ay.hi += m;
  }
  const double ml = 70, mr = 160, mt = 40, mb = 55;
  const double W = o.width, H = o.height, pw = W - ml - mr, ph = H - mt - mb;
  auto X = [&](double v) { return ml + (ax.T(v) - ax.lo) / (ax.hi - ax.lo) * pw; };
  auto Y = [&](double v) { return mt + ph - (ay.T(v) - ay.lo) / (ay.hi - ay.lo) * ph; };

  std::string svg = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
      "<rect width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n",
      o.width, o.height);
  if (!o.title.empty()) {
    svg += fmt::format("<text x=\"{:.1f}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">{}</text>\n",
                       ml + pw / 2, XmlEscape(o.title));
  }
  // Grid and ticks.
  for (const auto& [t, label] : Ticks(ax)) {
    const double x = ml + (t - ax.lo) / (ax.hi - ax.lo) * pw;
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#e5e5e5\"/>\n"
                       "<text x=\"{0:.1f}\" y=\"{3:.1f}\" text-anchor=\"middle\">{4}</text>\n",
                       x, mt, mt + ph, mt + ph + 16, XmlEscape(label));
  }
  for (const auto& [t, label] : Ticks(ay)) {
    const double y = mt + ph - (t - ay.lo) / (ay.hi - ay.lo) * ph;
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#e5e5e5\"/>\n"
                       "<text x=\"{3:.1f}\" y=\"{4:.1f}\" text-anchor=\"end\">{5}</text>\n",
                       ml, y, ml + pw, ml - 6, y + 4, XmlEscape(label));
  }
  svg += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#333\"/>\n",
                     ml, mt, pw, ph);
  if (!o.x_label.empty()) {
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n",
                       ml + pw / 2, H - 14, XmlEscape(o.x_label));
  }
  if (!o.y_label.empty()) {
    svg += fmt::format("<text transform=\"translate(18,{:.1f}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
                       mt + ph / 2, XmlEscape(o.y_label));
  }
  // Series.
  for (size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const char* color = kPalette[k % std::size(kPalette)];
    std::string path, marks;
    bool pen = false;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!ax.Valid(s.x[i]) || !ay.Valid(s.y[i])) {
        pen = false;
        continue;
      }
      const double x = X(s.x[i]), y = Y(s.y[i]);
      path += fmt::format("{}{:.1f},{:.1f} ", pen ? "L" : "M", x, y);
      pen = true;
      marks += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\"/>\n", x, y, color);
    }
    if (!path.empty()) {
      svg += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n", path, color);
    }
    svg += marks;
    const double ly = mt + 10 + 20.0 * k;
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"{3}\" stroke-width=\"2\"/>\n"
                       "<text x=\"{4:.1f}\" y=\"{5:.1f}\">{6}</text>\n",
                       ml + pw + 12, ly, ml + pw + 36, color, ml + pw + 42, ly + 4, XmlEscape(s.name));
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace counterswarm::io
