// Subcommand registry: each subcommand file registers itself with a static
// RegisterCommand, so adding a verb touches no shared file.
//
//   static RegisterCommand fly("", "fly", [](CLI::App& fly) { ...; fly.callback(...); },
//                              "Scripted flights ...");
//   static RegisterCommand bench_physics("bench", "physics", ...);   // counterswarm bench physics
//
// Callbacks report bad input by throwing counterswarm::Error; main prints it and exits 2.
#pragma once

#include <charconv>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "counterswarm/common/check.h"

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

/// The setup of a verb this build leaves out because it was configured without libtorch
/// (COUNTERSWARM_WITH_TORCH=OFF builds no nn/ or rl/): the verb still parses, and running it
/// throws an Error that names the build option and `verbs` ("perimeter train/eval").
inline std::function<void(CLI::App&)> NeedsTorch(std::string verbs) {
  return [verbs = std::move(verbs)](CLI::App& cmd) {
    cmd.allow_extras();
    cmd.callback([verbs] {
      throw Error(fmt::format("this counterswarm was built without libtorch "
                              "(COUNTERSWARM_WITH_TORCH=OFF), which builds nn/ and rl/; {} "
                              "need it",
                              verbs));
    });
  };
}

/// The process's argv joined (for meta.json), set by main.
const std::string& CommandLine();

/// Options every config-driven command shares: --config FILE and repeated --set key=value.
struct ConfigOptions {
  std::string config_file;
  std::vector<std::string> overrides;
};
/// `example` is one of this verb's own keys for the --set help, e.g. "physics.substep_s=0.001".
void AddConfigOptions(CLI::App& cmd, ConfigOptions* options, const std::string& example);
/// The config file a train verb starts from: --config, else on --resume the run's own
/// config.toml (precedence: defaults < this file < --set < flags); "" = defaults only.
std::string TrainConfigBase(const ConfigOptions& options, const std::string& out, bool resume);

/// A list option, the one list syntax of every verb: a comma list (--sizes 5,20,50), and the
/// flag may be repeated (--sizes 5 --sizes 20,50 appends); "--sizes 5 20" is refused
/// (20 is not an argument of --sizes).
template <class T>
CLI::Option* AddListOption(CLI::App& cmd, const std::string& name, std::vector<T>* values,
                           const std::string& description) {
  return cmd.add_option(name, *values, description + " (comma list; repeating the flag appends)")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->default_str(values->empty() ? "none" : fmt::format("{}", fmt::join(*values, ",")));
}

/// A whole number in [lo, hi], checked on the text: CLI11 alone wraps "-1" into a huge
/// unsigned seed and clamps "99999999999999999999" to INT64_MAX without a word.
inline CLI::Validator IntegerIn(int64_t lo, int64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        int64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [p, ec] = std::from_chars(text.data(), end, v);
        if (ec != std::errc() || p != end || v < lo || v > hi) {
          return "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                 "], got '" + text + "'";
        }
        return "";
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

}  // namespace counterswarm::app
