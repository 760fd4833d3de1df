#include "counterswarm/io/checkpoint.h"

#include <sstream>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/io/atomic_file.h"

namespace counterswarm::io {

namespace {
constexpr std::string_view kMagic = "counterswarm-checkpoint";
constexpr int kVersion = 1;
}  // namespace

const std::string* Checkpoint::Find(std::string_view name) const {
  for (const auto& [n, b] : sections)
    if (n == name) return &b;
  return nullptr;
}

const std::string& Checkpoint::Get(std::string_view name, const std::string& what) const {
  const std::string* s = Find(name);
  ThrowUnless(s != nullptr, "{}: the checkpoint has no '{}' section", what, name);
  return *s;
}

void Checkpoint::Set(std::string name, std::string bytes) {
  for (auto& [n, b] : sections) {
    if (n == name) {
      b = std::move(bytes);
      return;
    }
  }
  sections.emplace_back(std::move(name), std::move(bytes));
}

uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string SerializeCheckpoint(const Checkpoint& c) {
  ThrowUnless(!c.kind.empty() && c.kind.find_first_of(" \n") == std::string::npos,
              "checkpoint kind '{}' must be one word", c.kind);
  std::string out = fmt::format("{} {}\nkind {}\n", kMagic, kVersion, c.kind);
  for (const auto& [name, bytes] : c.sections) {
    ThrowUnless(!name.empty() && name.find_first_of(" \n") == std::string::npos,
                "checkpoint section name '{}' must be one word", name);
    out += fmt::format("section {} {} {:016x}\n", name, bytes.size(), Fnv1a64(bytes));
  }
  out += "end\n";
  for (const auto& [name, bytes] : c.sections) out += bytes;
  return out;
}

Checkpoint ParseCheckpoint(const std::string& bytes, const std::string& what,
                           std::string_view expected_kind) {
  Checkpoint c;
  if (bytes.size() >= 4 && bytes.compare(0, 4, "PK\x03\x04") == 0) {
    c.kind = std::string(expected_kind);
    c.sections.emplace_back("legacy", bytes);
    return c;
  }
  ThrowUnless(bytes.compare(0, kMagic.size(), kMagic) == 0,
              "{} is not a counterswarm checkpoint (no '{}' header)", what, kMagic);
  // Header lines up to "end\n".
  const size_t end = bytes.find("\nend\n");
  ThrowUnless(end != std::string::npos, "{}: truncated checkpoint (header has no end line)", what);
  std::istringstream header(bytes.substr(0, end + 1));
  std::string magic, key;
  int version = 0;
  header >> magic >> version;
  ThrowUnless(version == kVersion, "{} has checkpoint format {}, this build reads format {}",
              what, version, kVersion);
  header >> key >> c.kind;
  ThrowUnless(key == "kind" && !c.kind.empty(), "{}: malformed checkpoint header (no kind)", what);
  ThrowUnless(expected_kind.empty() || c.kind == expected_kind,
              "{} is a '{}' checkpoint, expected '{}'", what, c.kind, expected_kind);
  struct Entry {
    std::string name;
    size_t size;
    uint64_t sum;
  };
  std::vector<Entry> entries;
  while (header >> key) {
    ThrowUnless(key == "section", "{}: malformed checkpoint header line '{}'", what, key);
    Entry e;
    std::string hex;
    header >> e.name >> e.size >> hex;
    ThrowUnless(static_cast<bool>(header) && hex.size() == 16,
                "{}: malformed checkpoint section line", what);
    e.sum = std::stoull(hex, nullptr, 16);
    entries.push_back(std::move(e));
  }
  size_t offset = end + 5;
  size_t total = 0;
  for (const auto& e : entries) total += e.size;
  ThrowUnless(bytes.size() - offset == total,
              "{}: truncated or padded checkpoint: the header lists {} bytes of sections, the "
              "file holds {}",
              what, total, bytes.size() - offset);
  for (const auto& e : entries) {
    std::string section = bytes.substr(offset, e.size);
    offset += e.size;
    ThrowUnless(Fnv1a64(section) == e.sum,
                "{}: corrupt checkpoint: section '{}' fails its checksum", what, e.name);
    c.sections.emplace_back(e.name, std::move(section));
  }
  return c;
}

void WriteCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  AtomicWriteFile(path, SerializeCheckpoint(checkpoint));
}

Checkpoint ReadCheckpoint(const std::filesystem::path& path, std::string_view expected_kind) {
  ThrowUnless(std::filesystem::exists(path), "no checkpoint at {}", path.string());
  return ParseCheckpoint(ReadFile(path), path.string(), expected_kind);
}

}  // namespace counterswarm::io
