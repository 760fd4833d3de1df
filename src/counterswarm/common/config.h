// Configs are plain structs with documented defaults (DESIGN.md §3). Each config struct
// lists its fields once, in a Visit() template, and that one list drives strict TOML
// loading (unknown keys and wrong types are errors naming file, line and key), writing the
// fully resolved config back as TOML, and `--set key=value` overrides:
//
//   struct MotorParams {
//     double tau_s = 0.005;  // first-order motor time constant, s
//     template <class V> void Visit(V& v) { v("tau_s", tau_s); }
//     void Validate() const { ThrowUnless(tau_s > 0, "motor.tau_s must be > 0, got {}", tau_s); }
//   };
//   struct Settings { MotorParams motor;
//     template <class V> void Visit(V& v) { v.Section("motor", motor); } };
//
// Supported field types: bool, int, int64_t, uint64_t, double, float, std::string,
// std::vector<double|int|std::string>, std::array<double, N>; nested structs via
// v.Section(key, sub), arrays of tables via v.List(key, std::vector<Sub>&), and opaque
// sub-tables validated by their owner via v.Table(key, toml::table&).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <toml++/toml.h>

#include "counterswarm/common/check.h"

namespace counterswarm::config {

/// "file:line: " for messages about `node` (empty line part when unknown).
std::string Where(const std::string& source, const toml::node* node);

/// Parses TOML text; a syntax error becomes Error("source:line:col: description").
toml::table ParseToml(std::string_view text, const std::string& source);
/// Reads and parses a TOML file; missing/unreadable files are errors naming the path.
toml::table ParseTomlFile(const std::filesystem::path& path);

/// Applies one override "dotted.key=value" (value in TOML syntax; bare words are taken as
/// strings) to `table`, creating sub-tables as needed.
void ApplyOverride(toml::table* table, std::string_view assignment);

/// Strict reader: copies keys of a toml::table into struct fields, recording which keys
/// were consumed; Finish() rejects any key that no field claimed.
class Reader {
 public:
  Reader(const toml::table& table, std::string source, std::string prefix = "")
      : table_(table), source_(std::move(source)), prefix_(std::move(prefix)) {}

  template <typename T>
  void operator()(std::string_view key, T& field) {
    const toml::node* node = Claim(key);
    if (node) Read(*node, key, field);
  }

  template <typename S>
  void Section(std::string_view key, S& sub) {
    const toml::node* node = Claim(key);
    if (!node) return;
    const toml::table* t = node->as_table();
    ThrowUnless(t != nullptr, "{}key '{}' must be a table", Where(source_, node), Full(key));
    Reader reader(*t, source_, Full(key) + ".");
    sub.Visit(reader);
    reader.Finish();
  }

  /// An opaque sub-table, copied as is (its owner validates it, e.g. an env's config read
  /// through the env registry).
  void Table(std::string_view key, toml::table& out) {
    const toml::node* node = Claim(key);
    if (!node) return;
    const toml::table* t = node->as_table();
    ThrowUnless(t != nullptr, "{}key '{}' must be a table", Where(source_, node), Full(key));
    out = *t;
  }
  template <typename S>
  void List(std::string_view key, std::vector<S>& items) {
    const toml::node* node = Claim(key);
    if (!node) return;
    const toml::array* arr = node->as_array();
    ThrowUnless(arr != nullptr, "{}key '{}' must be an array of tables ([[{}]])",
                Where(source_, node), Full(key), Full(key));
    items.clear();
    for (size_t i = 0; i < arr->size(); ++i) {
      const toml::table* t = (*arr)[i].as_table();
      ThrowUnless(t != nullptr, "{}element {} of '{}' must be a table", Where(source_, &(*arr)[i]),
                  i, Full(key));
      S item{};
      Reader reader(*t, source_, Full(key) + "[" + std::to_string(i) + "].");
      item.Visit(reader);
      reader.Finish();
      items.push_back(std::move(item));
    }
  }

  /// Throws on the first key of the table that no field claimed.
  void Finish() const;

 private:
  const toml::node* Claim(std::string_view key);
  std::string Full(std::string_view key) const { return prefix_ + std::string(key); }
  [[noreturn]] void TypeError(const toml::node& node, std::string_view key,
                              std::string_view expected) const;

  void Read(const toml::node& n, std::string_view key, bool& out) const;
  void Read(const toml::node& n, std::string_view key, int& out) const;
  void Read(const toml::node& n, std::string_view key, int64_t& out) const;
  void Read(const toml::node& n, std::string_view key, uint64_t& out) const;
  void Read(const toml::node& n, std::string_view key, double& out) const;
  void Read(const toml::node& n, std::string_view key, float& out) const;
  void Read(const toml::node& n, std::string_view key, std::string& out) const;
  void Read(const toml::node& n, std::string_view key, std::vector<double>& out) const;
  void Read(const toml::node& n, std::string_view key, std::vector<int>& out) const;
  void Read(const toml::node& n, std::string_view key, std::vector<std::string>& out) const;
  template <size_t N>
  void Read(const toml::node& n, std::string_view key, std::array<double, N>& out) const {
    std::vector<double> v;
    Read(n, key, v);
    ThrowUnless(v.size() == N, "{}key '{}' must have {} numbers, got {}", Where(source_, &n),
                Full(key), N, v.size());
    for (size_t i = 0; i < N; ++i) out[i] = v[i];
  }

  const toml::table& table_;
  std::string source_;
  std::string prefix_;
  std::vector<std::string> claimed_;
};

/// The double whose shortest text is the float's shortest text (0.1f -> 0.1, not
/// 0.10000000149011612): a float field written as a TOML float reads back as the same float.
double FloatAsShortestDouble(float x);

/// Writes struct fields into a toml::table (the resolved config of a run directory).
class Writer {
 public:
  explicit Writer(toml::table* table) : table_(table) {}

  template <typename T>
  void operator()(std::string_view key, const T& field) {
    if constexpr (std::is_same_v<T, float>) {
      table_->insert_or_assign(key, FloatAsShortestDouble(field));
    } else if constexpr (std::is_same_v<T, uint64_t>) {
      table_->insert_or_assign(key, static_cast<int64_t>(field));
    } else if constexpr (std::is_same_v<T, int>) {
      table_->insert_or_assign(key, static_cast<int64_t>(field));
    } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
      table_->insert_or_assign(key, field);
    } else {  // vectors and arrays of scalars
      toml::array arr;
      for (const auto& x : field) {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, int>) {
          arr.push_back(static_cast<int64_t>(x));
        } else {
          arr.push_back(x);
        }
      }
      table_->insert_or_assign(key, std::move(arr));
    }
  }

  template <typename S>
  void Section(std::string_view key, const S& sub) {
    toml::table t;
    Writer w(&t);
    const_cast<S&>(sub).Visit(w);
    table_->insert_or_assign(key, std::move(t));
  }

  void Table(std::string_view key, const toml::table& t) { table_->insert_or_assign(key, t); }
  template <typename S>
  void List(std::string_view key, const std::vector<S>& items) {
    toml::array arr;
    for (const auto& item : items) {
      toml::table t;
      Writer w(&t);
      const_cast<S&>(item).Visit(w);
      arr.push_back(std::move(t));
    }
    table_->insert_or_assign(key, std::move(arr));
  }

 private:
  toml::table* table_;
};

/// Loads config struct C from a table (strict), then calls C::Validate().
template <typename C>
C FromTable(const toml::table& table, const std::string& source) {
  C c{};
  Reader reader(table, source);
  c.Visit(reader);
  reader.Finish();
  c.Validate();
  return c;
}

/// Loads config struct C from TOML text.
template <typename C>
C FromString(std::string_view text, const std::string& source = "<string>") {
  return FromTable<C>(ParseToml(text, source), source);
}

/// Loads config struct C from a TOML file, applying `overrides` ("key=value") on top.
template <typename C>
C FromFile(const std::filesystem::path& path, const std::vector<std::string>& overrides = {}) {
  toml::table t = ParseTomlFile(path);
  for (const auto& o : overrides) ApplyOverride(&t, o);
  return FromTable<C>(t, path.string());
}

/// Defaults + overrides, for commands run without a config file.
template <typename C>
C FromOverrides(const std::vector<std::string>& overrides) {
  toml::table t;
  for (const auto& o : overrides) ApplyOverride(&t, o);
  return FromTable<C>(t, "--set");
}

/// The fully resolved config as a TOML table / text.
template <typename C>
toml::table ToTable(const C& c) {
  toml::table t;
  Writer w(&t);
  const_cast<C&>(c).Visit(w);
  return t;
}
template <typename C>
std::string ToTomlString(const C& c) {
  std::ostringstream os;
  os << ToTable(c) << "\n";
  return os.str();
}

}  // namespace counterswarm::config
