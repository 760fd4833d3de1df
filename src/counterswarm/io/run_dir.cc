#include "counterswarm/io/run_dir.h"

#include <unistd.h>

#include <chrono>
#include <ctime>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/io/atomic_file.h"

#ifndef COUNTERSWARM_GIT_COMMIT
#define COUNTERSWARM_GIT_COMMIT "unknown"
#endif

namespace counterswarm::io {

std::string UtcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string JoinCommandLine(int argc, const char* const* argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    if (i) s += ' ';
    s += argv[i];
  }
  return s;
}

RunDir::RunDir(const std::filesystem::path& root, const std::string& resolved_config_toml,
               const std::string& command_line)
    : root_(root) {
  std::error_code ec;
  std::filesystem::create_directories(root_, ec);
  ThrowUnless(!ec, "cannot create run directory '{}': {}", root_.string(), ec.message());
  // checkpoints/ and replays/ appear with their first file (AtomicWriteFile creates parents):
  // a run directory holds only what was written.
  AtomicWriteFile(root_ / "config.toml", resolved_config_toml);
  char host[256] = "unknown";
  gethostname(host, sizeof(host) - 1);
  meta_ = {{"program", "counterswarm"},
           {"version", COUNTERSWARM_VERSION},
           {"git_commit", COUNTERSWARM_GIT_COMMIT},
           {"command_line", command_line},
           {"host", host},
           {"start_time", UtcNow()}};
  UpdateMeta(nlohmann::json::object());
}

void RunDir::UpdateMeta(const nlohmann::json& fields) {
  meta_.update(fields);
  AtomicWriteFile(root_ / "meta.json", meta_.dump(2) + "\n");
}

void RunDir::Finish(const nlohmann::json& summary) {
  nlohmann::json f = {{"end_time", UtcNow()}};
  if (!summary.empty()) f["summary"] = summary;
  UpdateMeta(f);
}

}  // namespace counterswarm::io
