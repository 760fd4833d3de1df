// `counterswarm env list | describe NAME`: the registered envs and their env cards (the
// spec every trainer, eval and the bindings read), built from the same TOML table the
// trainers use.
#include <cstdio>
#include <string>
#include <vector>

#include "command.h"
#include "counterswarm/common/config.h"
#include "counterswarm/env/registry/env_registry.h"
#include "env_config.h"

namespace counterswarm::app {
namespace {

struct DescribeOptions {
  std::string name;
  ConfigOptions config;
};

void Describe(const DescribeOptions& o) {
  const env::EnvEntry& entry = env::FindEnv(o.name);
  const EnvTable env_table =
      ReadEnvTable(o.config, {}, o.name, TopLevelKeys(entry.resolve(toml::table{}, "defaults")));
  const auto made = entry.make(env_table.table, env_table.source);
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
      AddConfigOptions(cmd, &o->config, "env.num_defenders=20");
      cmd.footer(
          "The card is built from the env's config: --config reads the file's [env] table (a "
          "train preset or a run's config.toml; [run], [model], [ppo] are ignored), --set "
          "overrides one key of it, spelled as in the file, e.g.\n"
          "  counterswarm env describe perimeter --set env.num_defenders=20 --set "
          "env.observation.max_foes=8");
      cmd.callback([o] { Describe(*o); });
    });

}  // namespace
}  // namespace counterswarm::app
