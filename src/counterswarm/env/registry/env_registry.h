// Envs by name: what a trainer, `eval`, `bench`, `counterswarm env describe` and the Python
// bindings use to find an env and build it from its TOML table. Adding an env = one entry
// in env_registry.cc (the list is explicit: static self-registration from static libraries
// is silently dropped by the linker).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/core/batched_env.h"
#include "counterswarm/env/core/env.h"

namespace counterswarm::env {

struct EnvEntry {
  std::string name;
  std::string summary;  // one line for `counterswarm env list`
  // Builds one env from its config table (empty = defaults); `source` names the file (or
  // "--set") in errors. Throws Error on unknown keys or bad values.
  std::function<std::unique_ptr<Env>(const toml::table& table, const std::string& source)> make;
  // The fully resolved config of `table` (defaults filled in) as TOML text.
  std::function<std::string(const toml::table& table, const std::string& source)> resolve;
};

/// Every registered env, in name order.
const std::vector<EnvEntry>& EnvRegistry();
/// The entry named `name`; throws Error naming the known envs.
const EnvEntry& FindEnv(std::string_view name);
/// E envs `name` built from `table`, env e seeded Rng(seed, e), stepped on `pool`.
BatchedEnv MakeBatchedEnv(std::string_view name, const toml::table& table,
                          const std::string& source, int num_envs, uint64_t seed,
                          ThreadPool* pool = nullptr);

}  // namespace counterswarm::env
