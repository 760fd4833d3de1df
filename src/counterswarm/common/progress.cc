#include "counterswarm/common/progress.h"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

namespace counterswarm {

std::string FormatRate(double rate) {
  if (rate >= 100) return fmt::format("{:.0f}", rate);
  return fmt::format("{:.3g}", rate);
}

Progress::Progress(std::string label, int64_t total, std::string unit, int64_t start)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), start_done_(start),
      last_done_(start),
      tty_(isatty(fileno(stderr)) != 0), start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

double Progress::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::Update(int64_t done, const std::string& extra) {
  last_done_ = done;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (tty_ ? 0.2 : 5.0)) return;
  last_print_ = now;
  Print(done, extra, false);
}

void Progress::Finish(const std::string& extra) { Print(last_done_, extra, true); }

void Progress::Print(int64_t done, const std::string& extra, bool final) {
  const double t = ElapsedSeconds();
  const double rate = t > 0 ? static_cast<double>(done - start_done_) / t : 0.0;
  const double eta = rate > 0 && total_ > done ? (total_ - done) / rate : 0.0;
  // Three significant digits: slow units (scenarios, episodes) must not print "0/s".
  std::string line = fmt::format("{}  {}/{} {}  {} {}/s  {:.0f}s elapsed  eta {:.0f}s  {}",
                                 label_, done, total_, unit_, FormatRate(rate), unit_, t, eta,
                                 extra);
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

}  // namespace counterswarm
