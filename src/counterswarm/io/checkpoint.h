// Checkpoint files: named binary sections behind a small text header with each section's
// size and an FNV-1a checksum, written atomically (atomic_file.h). A reader can then tell a
// truncated or corrupt file, or a checkpoint of another kind, from a good one with a clear
// error instead of a deserialiser's trace.
//
//   counterswarm-checkpoint 1\n
//   kind <kind>\n                       e.g. "ppo"
//   section <name> <bytes> <fnv1a64 hex>\n   (one line per section, in order)
//   end\n
//   <section bytes, concatenated in header order>
//
// Files that start with a zip signature ("PK\3\4": a bare torch archive, as written before
// this format) are read as one legacy section named "legacy".
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace counterswarm::io {

struct Checkpoint {
  std::string kind;
  std::vector<std::pair<std::string, std::string>> sections;  // (name, bytes), in file order

  /// The section named `name`, or nullptr.
  const std::string* Find(std::string_view name) const;
  /// The section named `name`; throws Error naming `what` (the file) when it is absent.
  const std::string& Get(std::string_view name, const std::string& what) const;
  /// Adds (or replaces) a section.
  void Set(std::string name, std::string bytes);
};

/// 64-bit FNV-1a of `bytes`.
uint64_t Fnv1a64(std::string_view bytes);

/// The file's bytes for `checkpoint`.
std::string SerializeCheckpoint(const Checkpoint& checkpoint);
/// Parses checkpoint bytes; `what` names the source in errors. Throws Error for a foreign
/// file, a wrong format version, a kind other than `expected_kind` (when non-empty), a
/// truncated file (sizes do not add up) or a checksum mismatch.
Checkpoint ParseCheckpoint(const std::string& bytes, const std::string& what,
                           std::string_view expected_kind = "");

/// Atomic write (temp file, fsync, rename).
void WriteCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);
/// Reads and verifies `path` (see ParseCheckpoint); a missing file is an Error naming it.
Checkpoint ReadCheckpoint(const std::filesystem::path& path, std::string_view expected_kind = "");

}  // namespace counterswarm::io
