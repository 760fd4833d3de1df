// Atomic file writes: a reader never sees a half-written checkpoint, result or replay.
// Write to a temporary file in the same directory, fsync it, rename over the target,
// fsync the directory.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace counterswarm::io {

/// Atomically replaces `path` with `bytes`. Creates parent directories. Throws Error
/// naming the path on failure and leaves no temporary file behind.
void AtomicWriteFile(const std::filesystem::path& path, std::string_view bytes);

/// Reads a whole file; throws Error naming the path when it cannot be read.
std::string ReadFile(const std::filesystem::path& path);

}  // namespace counterswarm::io
