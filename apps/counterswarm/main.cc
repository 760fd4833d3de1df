// counterswarm: the command-line entry point. Each verb lives in its own file and registers
// itself (command.h); this file only assembles them, parses and reports errors.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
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

void AddConfigOptions(CLI::App& cmd, ConfigOptions* options, const std::string& example) {
  cmd.add_option("--config", options->config_file, "TOML config file")
      ->check(CLI::ExistingFile)
      ->default_str("none: the built-in defaults");
  cmd.add_option("--set", options->overrides,
                 "override one config key, spelled as in the config file, e.g. --set " + example +
                     " (repeatable)")
      ->allow_extra_args(false)
      ->default_str("none");
}

std::string TrainConfigBase(const ConfigOptions& options, const std::string& out, bool resume) {
  if (!options.config_file.empty()) return options.config_file;
  const std::filesystem::path own = std::filesystem::path(out) / "config.toml";
  return resume && std::filesystem::exists(own) ? own.string() : std::string();
}

}  // namespace counterswarm::app

int main(int argc, char** argv) {
  using namespace counterswarm;
  app::g_command_line = io::JoinCommandLine(argc, argv);
  CLI::App cli{"counterswarm: counter-drone swarm research toolkit (simulation, RL, radio models)"};
  cli.set_version_flag("--version", std::string("counterswarm ") + COUNTERSWARM_VERSION);
  cli.require_subcommand(1);
  // --help shows every option's default (subcommands inherit this); options whose default
  // is "take it from the config" say so with their own default_str.
  cli.option_defaults()->always_capture_default();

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

  // Exit status: 0 on success (--help and --version included); 2 for every user error, both
  // the command line CLI11 rejects (unknown flag, missing argument, value out of range) and
  // bad input a verb reports by throwing Error; a verb's own non-zero status passes
  // through (CLI::RuntimeError, e.g. a failed benchmark run); 3 for anything unexpected.
  try {
    cli.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return cli.exit(e);  // prints the help or the version
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "counterswarm: error: %s\nRun with --help for more information.\n",
                 e.what());
    return 2;
  } catch (const Error& e) {
    std::fprintf(stderr, "counterswarm: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "counterswarm: unexpected error: %s\n", e.what());
    return 3;
  }
  return 0;
}
