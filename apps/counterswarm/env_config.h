// The env of a config, in the one layout every verb that takes an env reads (the layout of
// `perimeter train` and `train`): the env's keys live in the file's [env] table and are
// spelled env.KEY on --set (--set env.num_defenders=20). A verb that only needs the env
// (perimeter baselines, env describe) ignores the trainer's [run], [model] and [ppo]
// tables, so one preset serves every verb. An env key at the root of the file (the old
// layout) is an error that says where it belongs.
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "command.h"

namespace counterswarm::app {

struct EnvTable {
  toml::table table;   // the [env] table with --set applied, without `name`
  std::string source;  // the --config file, or "--set"
};

/// The [env] table of `o` (--config file, then --set, then `extra` overrides on top) for
/// the env `env_name`. `env_keys` are the env's own top-level keys (for the hint when one
/// stands at the root). A [env] name other than `env_name` is an error.
EnvTable ReadEnvTable(const ConfigOptions& o, const std::vector<std::string>& extra,
                      const std::string& env_name, const std::vector<std::string>& env_keys);

/// The top-level keys of a TOML text (e.g. an env's resolved defaults).
std::vector<std::string> TopLevelKeys(const std::string& toml_text);

}  // namespace counterswarm::app
