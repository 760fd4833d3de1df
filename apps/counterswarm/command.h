// Subcommand registry: each subcommand file registers itself with a static
// RegisterCommand, so adding a verb touches no shared file.
//
//   static RegisterCommand fly("", "fly", [](CLI::App& fly) { ...; fly.callback(...); },
//                              "Scripted flights ...");
//   static RegisterCommand bench_physics("bench", "physics", ...);   // counterswarm bench physics
//
// Callbacks report bad input by throwing counterswarm::Error; main prints it and exits 2.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace counterswarm::app {

struct CommandEntry {
  std::string parent;  // "" for a top-level verb, else the top-level verb it sits under
  std::string name;
  std::string description;
  std::function<void(CLI::App&)> setup;  // adds options and the callback
};

std::vector<CommandEntry>& CommandRegistry();

struct RegisterCommand {
  RegisterCommand(std::string parent, std::string name, std::string description,
                  std::function<void(CLI::App&)> setup) {
    CommandRegistry().push_back(
        {std::move(parent), std::move(name), std::move(description), std::move(setup)});
  }
};

/// The process's argv joined (for meta.json), set by main.
const std::string& CommandLine();

/// Options every config-driven command shares: --config FILE and repeated --set key=value.
struct ConfigOptions {
  std::string config_file;
  std::vector<std::string> overrides;
};
void AddConfigOptions(CLI::App& cmd, ConfigOptions* options);

}  // namespace counterswarm::app
