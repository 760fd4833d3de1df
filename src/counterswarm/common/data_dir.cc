#include "counterswarm/common/data_dir.h"

#include <algorithm>
#include <cstdlib>
#include <system_error>

// Compile definitions of this file only (common/CMakeLists.txt), so that no other
// translation unit carries an absolute path of the checkout:
//   COUNTERSWARM_INSTALL_DATA_REL  data folder relative to the binary's folder, installed
//   COUNTERSWARM_BUILD_DIR         the build tree (absolute)
//   COUNTERSWARM_SOURCE_DATA_DIR   the source tree's data/ (absolute)
#ifndef COUNTERSWARM_INSTALL_DATA_REL
#define COUNTERSWARM_INSTALL_DATA_REL "../share/counterswarm"
#endif

namespace counterswarm {
namespace {

namespace fs = std::filesystem;

// Folder of the running executable (Linux: /proc/self/exe, symlinks resolved); empty if unknown.
fs::path ExeDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

#if defined(COUNTERSWARM_BUILD_DIR) && defined(COUNTERSWARM_SOURCE_DATA_DIR)
// True when `p` is `dir` or lies below it (both absolute, normalised).
bool IsInside(const fs::path& p, const fs::path& dir) {
  return std::mismatch(dir.begin(), dir.end(), p.begin(), p.end()).first == dir.end();
}
#endif

}  // namespace

fs::path DataDir() {
  const char* env = std::getenv("COUNTERSWARM_DATA_DIR");
  if (env && *env) return fs::path(env);

  const fs::path exe_dir = ExeDir();
  if (exe_dir.empty()) return fs::path("data");  // no /proc: relative to the working directory
  const fs::path installed = (exe_dir / COUNTERSWARM_INSTALL_DATA_REL).lexically_normal();
  std::error_code ec;
  if (fs::is_directory(installed / "airframes", ec)) return installed;

#if defined(COUNTERSWARM_BUILD_DIR) && defined(COUNTERSWARM_SOURCE_DATA_DIR)
  const fs::path build_dir = fs::weakly_canonical(COUNTERSWARM_BUILD_DIR, ec);
  if (!ec && IsInside(exe_dir, build_dir)) return fs::path(COUNTERSWARM_SOURCE_DATA_DIR);
#endif
  return installed;
}

}  // namespace counterswarm
