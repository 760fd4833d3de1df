#include "out_dir.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "counterswarm/common/check.h"

namespace counterswarm::app {

namespace fs = std::filesystem;

void AddForceFlag(CLI::App& cmd, bool* force) {
  cmd.add_flag("--force", *force,
               "replace the run directory in --out if it already holds one (its files are "
               "deleted first); without it a non-empty --out is refused");
}

namespace {

// A directory some counterswarm verb wrote: its meta.json says program = "counterswarm".
bool IsOurRunDir(const fs::path& dir) {
  std::ifstream in(dir / "meta.json");
  if (!in) return false;
  const nlohmann::json meta = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return meta.is_object() && meta.value("program", "") == "counterswarm";
}

}  // namespace

void PrepareOutDir(const std::string& out, bool force, bool resume_hint) {
  const fs::path dir(out);
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  ThrowUnless(fs::is_directory(dir, ec), "--out {} exists and is not a directory", out);
  if (fs::is_empty(dir, ec)) return;
  if (!force) {
    throw Error(fmt::format(
        "--out {} already exists and is not empty; pass {}--force to replace it, or choose "
        "another --out",
        out, resume_hint ? "--resume to continue the run in it, " : ""));
  }
  ThrowUnless(IsOurRunDir(dir),
              "--force: {} is not a counterswarm run directory (no meta.json written by "
              "counterswarm); refusing to delete its files; choose another --out",
              out);
  for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
}

}  // namespace counterswarm::app
