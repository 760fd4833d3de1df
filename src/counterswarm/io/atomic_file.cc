#include "counterswarm/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "counterswarm/common/check.h"

namespace counterswarm::io {

void AtomicWriteFile(const std::filesystem::path& path, std::string_view bytes) {
  namespace fs = std::filesystem;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(dir, ec);
  ThrowUnless(!ec, "cannot create directory '{}': {}", dir.string(), ec.message());

  // Built with append, not "." + string&&: g++ 12 warns falsely on the latter (-Wrestrict).
  std::string name = ".";
  name.append(path.filename().string()).append(".tmpXXXXXX");
  std::string tmpl = (dir / name).string();
  const int fd = mkstemp(tmpl.data());
  ThrowUnless(fd >= 0, "cannot create temporary file for '{}': {}", path.string(),
              std::strerror(errno));
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmpl.c_str());
      throw Error(fmt::format("cannot write '{}': {}", path.string(), why));
    }
    written += static_cast<size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  ::fchmod(fd, 0644);
  ::close(fd);
  if (!synced || ::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmpl.c_str());
    throw Error(fmt::format("cannot write '{}': {}", path.string(), why));
  }
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  ThrowUnless(in.good(), "cannot open '{}' for reading", path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace counterswarm::io
