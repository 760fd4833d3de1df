// One run = one directory (DESIGN.md §5):
//   config.toml   fully resolved config     meta.json   version, commit, command, host, times
//   metrics.csv   one row per interval      checkpoints/, replays/
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace counterswarm::io {

class RunDir {
 public:
  /// Creates (or reopens, for --resume) `root`, writes config.toml and meta.json atomically.
  /// checkpoints/ and replays/ are created by the first file written into them.
  /// `command_line` is recorded verbatim.
  RunDir(const std::filesystem::path& root, const std::string& resolved_config_toml,
         const std::string& command_line);

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path metrics_csv() const { return root_ / "metrics.csv"; }
  std::filesystem::path checkpoints() const { return root_ / "checkpoints"; }
  std::filesystem::path replays() const { return root_ / "replays"; }

  /// Merges `fields` into meta.json (e.g. a result summary) and rewrites it atomically.
  void UpdateMeta(const nlohmann::json& fields);
  /// Records the end time (and `summary`, if given) in meta.json.
  void Finish(const nlohmann::json& summary = nlohmann::json::object());

 private:
  std::filesystem::path root_;
  nlohmann::json meta_;
};

/// argv joined with spaces (for meta.json).
std::string JoinCommandLine(int argc, const char* const* argv);
/// ISO-8601 UTC timestamp of now.
std::string UtcNow();

}  // namespace counterswarm::io
