// Three tiers of error handling (DESIGN.md §3):
//   CS_ASSERT(cond)              internal invariant, debug builds only;
//   CS_DEMAND(cond, msg)         always-on invariant: prints file:line and aborts;
//   ThrowUnless(cond, fmt, ...)  user input (configs, files, API arguments): throws
//                                counterswarm::Error with a message naming what was wrong.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace counterswarm {

/// The one exception type thrown at API and file boundaries. what() is meant for the user.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Throws Error(fmt::format(format, args...)) unless `condition` holds.
template <typename... Args>
inline void ThrowUnless(bool condition, fmt::format_string<Args...> format, Args&&... args) {
  if (!condition) throw Error(fmt::format(format, std::forward<Args>(args)...));
}

namespace internal {
[[noreturn]] inline void DemandFailed(const char* expr, const char* msg, const char* file,
                                      int line) {
  std::fprintf(stderr, "counterswarm: internal error at %s:%d: %s (%s)\n", file, line, msg, expr);
  std::abort();
}
}  // namespace internal

}  // namespace counterswarm

#define CS_DEMAND(cond, msg)                                                     \
  do {                                                                           \
    if (!(cond)) ::counterswarm::internal::DemandFailed(#cond, msg, __FILE__, __LINE__); \
  } while (0)

#ifdef NDEBUG
#define CS_ASSERT(cond) ((void)0)
#else
#define CS_ASSERT(cond) CS_DEMAND(cond, "assertion failed")
#endif
