// A progress line for long work: "label  done/total  rate/s  eta  extra".
// On a terminal it rewrites one line; otherwise (CI logs) it prints at most every few
// seconds so logs stay short.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace counterswarm {

/// A rate with at least three significant digits ("12345", "0.25").
std::string FormatRate(double rate);

class Progress {
 public:
  /// `start` units were done before this process began (a resumed run): the rate and the
  /// ETA count only the work done since.
  Progress(std::string label, int64_t total, std::string unit = "steps", int64_t start = 0);
  /// Reports that `done` of `total` units are finished; `extra` is appended (e.g. reward).
  void Update(int64_t done, const std::string& extra = "");
  /// Prints the final line (always) and a newline.
  void Finish(const std::string& extra = "");
  /// Seconds since construction.
  double ElapsedSeconds() const;

 private:
  void Print(int64_t done, const std::string& extra, bool final);
  std::string label_, unit_;
  int64_t total_;
  int64_t start_done_ = 0;
  int64_t last_done_ = 0;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace counterswarm
