// `counterswarm env list | describe NAME`: the registered envs and their env cards (the
// spec every trainer, eval and the bindings read), built from the same TOML table the
// trainers use.
#include <cstdio>
#include <string>
#include <vector>

#include "command.h"
#include "counterswarm/common/config.h"
#include "counterswarm/env/registry/env_registry.h"

namespace counterswarm::app {
namespace {

struct DescribeOptions {
  std::string name;
  ConfigOptions config;
};

// The env table of a config file: its [env] table when it has one (a run's config.toml or
// a train preset), else the whole file (an env preset such as configs/perimeter-thesis.toml).
toml::table EnvTable(const ConfigOptions& o) {
  toml::table table;
  if (!o.config_file.empty()) {
    const toml::table file = config::ParseTomlFile(o.config_file);
    if (const toml::table* env = file["env"].as_table()) {
      table = *env;
    } else {
      table = file;
    }
  }
  for (const auto& s : o.overrides) config::ApplyOverride(&table, s);
  return table;
}

void Describe(const DescribeOptions& o) {
  const env::EnvEntry& entry = env::FindEnv(o.name);
  const std::string source = o.config.config_file.empty() ? "--set" : o.config.config_file;
  const auto made = entry.make(EnvTable(o.config), source);
  std::fputs(made->spec().Card().c_str(), stdout);
}

RegisterCommand env_verb("", "env", "registered envs and their env cards (list | describe)",
                         [](CLI::App& cmd) { cmd.require_subcommand(1); });

RegisterCommand env_list("env", "list", "list the registered envs", [](CLI::App& cmd) {
  cmd.callback([] {
    for (const auto& e : env::EnvRegistry()) std::printf("%-12s %s\n", e.name.c_str(), e.summary.c_str());
  });
});

RegisterCommand env_describe(
    "env", "describe", "print an env's card: observation fields, action, rewards, terminations",
    [](CLI::App& cmd) {
      auto o = std::make_shared<DescribeOptions>();
      cmd.add_option("name", o->name, "env name (see `counterswarm env list`)")->required();
      AddConfigOptions(cmd, &o->config);
      cmd.footer(
          "The card is built from the env's config: --config reads the file's [env] table (or "
          "the whole file when it has none), --set overrides one key of it, e.g.\n"
          "  counterswarm env describe perimeter --set num_defenders=20 --set "
          "observation.max_foes=8");
      cmd.callback([o] { Describe(*o); });
    });

}  // namespace
}  // namespace counterswarm::app
