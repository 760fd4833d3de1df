#define TOML_IMPLEMENTATION
// toml++ prints floats through std::to_chars (the shortest text that reads back exactly:
// 0.1, not 0.10000000000000001) only when told to; its default, off for g++ (written
// before g++ 11 had floating to_chars), prints 17 significant digits. The printing code is
// compiled in this file only (TOML_HEADER_ONLY=0), so this one define covers every
// config.toml and replay header the project writes.
#define TOML_FLOAT_CHARCONV 1
#include "counterswarm/common/config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace counterswarm::config {

std::string Where(const std::string& source, const toml::node* node) {
  if (node && node->source().begin.line > 0) {
    return fmt::format("{}:{}: ", source, node->source().begin.line);
  }
  return source + ": ";
}

toml::table ParseToml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}:{}:{}: TOML syntax error: {}", source, e.source().begin.line,
                            e.source().begin.column, e.description()));
  }
}

toml::table ParseTomlFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  ThrowUnless(in.good(), "cannot open config file '{}'", path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseToml(ss.str(), path.string());
}

void ApplyOverride(toml::table* table, std::string_view assignment) {
  const size_t eq = assignment.find('=');
  ThrowUnless(eq != std::string_view::npos && eq > 0,
              "override '{}' must look like key=value (e.g. physics.dt=0.002)", assignment);
  std::string key(assignment.substr(0, eq));
  std::string value(assignment.substr(eq + 1));
  key.erase(std::remove(key.begin(), key.end(), ' '), key.end());
  // Parse the value as TOML; a bare word that is not valid TOML is taken as a string.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{};
    parsed.insert("v", value);
  }
  toml::table* node = table;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
    ThrowUnless(!part.empty(), "override '{}' has an empty key part", assignment);
    if (dot == std::string::npos) {
      node->insert_or_assign(part, *parsed.get("v"));
      return;
    }
    toml::node* child = node->get(part);
    if (!child) {
      node->insert(part, toml::table{});
      child = node->get(part);
    }
    ThrowUnless(child->is_table(), "override '{}': '{}' is not a table", assignment, part);
    node = child->as_table();
    start = dot + 1;
  }
}

double FloatAsShortestDouble(float x) {
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof(buf), x).ptr;
  double d = x;
  std::from_chars(buf, end, d);  // cannot fail on to_chars output; d keeps x if it did
  return d;
}

const toml::node* Reader::Claim(std::string_view key) {
  claimed_.emplace_back(key);
  return table_.get(key);
}

void Reader::Finish() const {
  for (const auto& [k, v] : table_) {
    const std::string_view name = k.str();
    if (std::find(claimed_.begin(), claimed_.end(), name) == claimed_.end()) {
      std::string expected;
      for (const auto& c : claimed_) expected += (expected.empty() ? "" : ", ") + c;
      throw Error(fmt::format("{}unknown key '{}{}' (expected one of: {})", Where(source_, &v),
                              prefix_, name, expected));
    }
  }
}

void Reader::TypeError(const toml::node& node, std::string_view key,
                       std::string_view expected) const {
  throw Error(fmt::format("{}key '{}' must be {}, got {}", Where(source_, &node), Full(key),
                          expected, toml::impl::node_type_friendly_names[static_cast<int>(node.type())]));
}

void Reader::Read(const toml::node& n, std::string_view key, bool& out) const {
  if (!n.is_boolean()) TypeError(n, key, "a boolean");
  out = n.as_boolean()->get();
}

void Reader::Read(const toml::node& n, std::string_view key, int64_t& out) const {
  if (!n.is_integer()) TypeError(n, key, "an integer");
  out = n.as_integer()->get();
}

void Reader::Read(const toml::node& n, std::string_view key, int& out) const {
  int64_t v = 0;
  Read(n, key, v);
  ThrowUnless(v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max(),
              "{}key '{}' = {} does not fit a 32-bit integer", Where(source_, &n), Full(key), v);
  out = static_cast<int>(v);
}

void Reader::Read(const toml::node& n, std::string_view key, uint64_t& out) const {
  int64_t v = 0;
  Read(n, key, v);
  ThrowUnless(v >= 0, "{}key '{}' must be >= 0, got {}", Where(source_, &n), Full(key), v);
  out = static_cast<uint64_t>(v);
}

void Reader::Read(const toml::node& n, std::string_view key, double& out) const {
  if (n.is_integer()) {
    out = static_cast<double>(n.as_integer()->get());
  } else if (n.is_floating_point()) {
    out = n.as_floating_point()->get();
  } else {
    TypeError(n, key, "a number");
  }
  ThrowUnless(std::isfinite(out), "{}key '{}' must be finite, got {}", Where(source_, &n),
              Full(key), out);
}

void Reader::Read(const toml::node& n, std::string_view key, float& out) const {
  double v = 0;
  Read(n, key, v);
  out = static_cast<float>(v);
}

void Reader::Read(const toml::node& n, std::string_view key, std::string& out) const {
  if (!n.is_string()) TypeError(n, key, "a string");
  out = n.as_string()->get();
}

void Reader::Read(const toml::node& n, std::string_view key, std::vector<double>& out) const {
  const toml::array* arr = n.as_array();
  if (!arr) TypeError(n, key, "an array of numbers");
  out.clear();
  for (const auto& e : *arr) {
    double v = 0;
    Read(e, key, v);
    out.push_back(v);
  }
}

void Reader::Read(const toml::node& n, std::string_view key, std::vector<int>& out) const {
  const toml::array* arr = n.as_array();
  if (!arr) TypeError(n, key, "an array of integers");
  out.clear();
  for (const auto& e : *arr) {
    int v = 0;
    Read(e, key, v);
    out.push_back(v);
  }
}

void Reader::Read(const toml::node& n, std::string_view key,
                  std::vector<std::string>& out) const {
  const toml::array* arr = n.as_array();
  if (!arr) TypeError(n, key, "an array of strings");
  out.clear();
  for (const auto& e : *arr) {
    std::string v;
    Read(e, key, v);
    out.push_back(v);
  }
}

}  // namespace counterswarm::config
