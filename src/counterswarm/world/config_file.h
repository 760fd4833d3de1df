// Loading the world's config files (settings, fly configs, missions) so that range errors
// name the line, as unknown keys and wrong types already do (common/config.h).
//
// Range checks live in each struct's Validate() and name the key they check
// ("physics.wind_mps entries must be ...", "vehicles[1]: vehicle 'b': start_yaw_deg ...",
// "mission step 2 (steps[2]): target_m ..."), not where it was set. WhereKeyOf finds that
// key in the table that was read (every segment of its dotted path, in order, as whole
// words of the message; the longest path wins) and gives "FILE:LINE: " from the node's
// source position, or "--set: " when a --set override gave the value.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"

namespace counterswarm::world {

/// "FILE:LINE: " of the key `message` names, "--set: " when an override set it; "" when
/// the message names no key of `table` or already starts with `source`.
std::string WhereKeyOf(const toml::table& table, const std::string& source,
                       const std::string& message);

/// config::FromTable, with a Validate() error prefixed by WhereKeyOf.
template <class C>
C FromTableLocated(const toml::table& table, const std::string& source) {
  try {
    return config::FromTable<C>(table, source);
  } catch (const Error& e) {
    const std::string where = WhereKeyOf(table, source, e.what());
    if (where.empty()) throw;
    throw Error(where + e.what());
  }
}

/// Reads `path`, applies the "key=value" overrides and loads C (FromTableLocated).
template <class C>
C LoadConfigFile(const std::filesystem::path& path,
                 const std::vector<std::string>& overrides = {}) {
  toml::table t = config::ParseTomlFile(path);
  for (const auto& o : overrides) config::ApplyOverride(&t, o);
  return FromTableLocated<C>(t, path.string());
}

}  // namespace counterswarm::world
