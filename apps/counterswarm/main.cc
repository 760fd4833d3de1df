// counterswarm: the command-line entry point. Each verb lives in its own file and registers
// itself (command.h); this file only assembles them, parses and reports errors.
#include <algorithm>
#include <cstdio>
#include <map>

#include <CLI/CLI.hpp>

#include "command.h"
#include "counterswarm/common/check.h"
#include "counterswarm/io/run_dir.h"

namespace counterswarm::app {

std::vector<CommandEntry>& CommandRegistry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

namespace {
std::string g_command_line;
}
const std::string& CommandLine() { return g_command_line; }

void AddConfigOptions(CLI::App& cmd, ConfigOptions* options) {
  cmd.add_option("--config", options->config_file, "TOML config file (defaults when omitted)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--set", options->overrides,
                 "override one config key, e.g. --set physics.substep_s=0.001 (repeatable)");
}

}  // namespace counterswarm::app

int main(int argc, char** argv) {
  using namespace counterswarm;
  app::g_command_line = io::JoinCommandLine(argc, argv);
  CLI::App cli{"counterswarm: counter-drone swarm research toolkit (simulation, RL, radio models)"};
  cli.set_version_flag("--version", std::string("counterswarm ") + COUNTERSWARM_VERSION);
  cli.require_subcommand(1);

  auto entries = app::CommandRegistry();
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return std::tie(a.parent, a.name) < std::tie(b.parent, b.name);
  });
  std::map<std::string, CLI::App*> parents;
  for (const auto& e : entries) {
    CLI::App* parent = &cli;
    if (!e.parent.empty()) {
      auto it = parents.find(e.parent);
      if (it == parents.end()) {
        CLI::App* p = cli.add_subcommand(e.parent, e.parent + " subcommands");
        p->require_subcommand(1);
        it = parents.emplace(e.parent, p).first;
      }
      parent = it->second;
    }
    CLI::App* sub = parent->add_subcommand(e.name, e.description);
    if (e.parent.empty()) parents[e.name] = sub;
    e.setup(*sub);
  }

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  } catch (const Error& e) {
    std::fprintf(stderr, "counterswarm: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "counterswarm: unexpected error: %s\n", e.what());
    return 3;
  }
  return 0;
}
