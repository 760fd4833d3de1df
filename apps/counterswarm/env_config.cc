#include "env_config.h"

#include <algorithm>
#include <utility>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"

namespace counterswarm::app {

EnvTable ReadEnvTable(const ConfigOptions& o, const std::vector<std::string>& extra,
                      const std::string& env_name, const std::vector<std::string>& env_keys) {
  const std::string source = o.config_file.empty() ? "--set" : o.config_file;
  toml::table file = o.config_file.empty() ? toml::table{} : config::ParseTomlFile(o.config_file);
  for (const auto& s : o.overrides) config::ApplyOverride(&file, s);
  for (const auto& s : extra) config::ApplyOverride(&file, s);
  for (const auto& [key, node] : file) {
    const std::string k(key.str());
    if (k == "env" || k == "run" || k == "model" || k == "ppo") continue;
    const std::string where = config::Where(source, &node);
    ThrowUnless(std::find(env_keys.begin(), env_keys.end(), k) == env_keys.end(),
                "{}'{}' is a key of the {} env: it belongs in the [env] table (every verb reads "
                "the env from [env]; on the command line --set env.{}=...)",
                where, k, env_name, k);
    throw Error(fmt::format("{}unknown key '{}' (a config has the tables env, run, model, ppo)",
                            where, k));
  }
  EnvTable out{toml::table{}, source};
  if (toml::node* env = file.get("env")) {
    ThrowUnless(env->is_table(), "{}key 'env' must be a table ([env])", config::Where(source, env));
    out.table = std::move(*env->as_table());  // a move keeps the nodes' lines (a copy drops them)
  }
  if (const toml::node* name = out.table.get("name")) {
    const std::string given = name->value_or(std::string());
    ThrowUnless(given == env_name, "{}env.name = '{}', but this verb takes the {} env",
                config::Where(source, name), given, env_name);
    out.table.erase("name");
  }
  return out;
}

std::vector<std::string> TopLevelKeys(const std::string& toml_text) {
  std::vector<std::string> keys;
  for (const auto& [key, node] : config::ParseToml(toml_text, "defaults")) keys.emplace_back(key.str());
  return keys;
}

}  // namespace counterswarm::app
