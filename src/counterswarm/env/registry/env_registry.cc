#include "counterswarm/env/registry/env_registry.h"

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/env/dogfight/dogfight_env.h"
#include "counterswarm/env/flight/flight_env.h"
#include "counterswarm/env/perimeter/perimeter_env.h"

namespace counterswarm::env {

namespace {

// An entry for an env whose config struct C (with Visit/Validate) builds it as E(C).
template <class C, class E>
EnvEntry Entry(std::string name, std::string summary) {
  EnvEntry e;
  e.name = std::move(name);
  e.summary = std::move(summary);
  e.make = [](const toml::table& table, const std::string& source) -> std::unique_ptr<Env> {
    return std::make_unique<E>(config::FromTable<C>(table, source));
  };
  e.resolve = [](const toml::table& table, const std::string& source) {
    return config::ToTomlString(config::FromTable<C>(table, source));
  };
  return e;
}

}  // namespace

const std::vector<EnvEntry>& EnvRegistry() {
  static const std::vector<EnvEntry> entries = {
      Entry<dogfight::DogfightConfig, dogfight::DogfightEnv>(
          "dogfight", "1-vs-1 quadrotor dogfight (real physics): trainee vs frozen trainer, "
                      "interdiction cone, thesis ch. 2 (3-D)"),
      Entry<flight::FlightConfig, flight::FlightEnv>(
          "flight", "one quadrotor (real physics) flies to a random waypoint and holds it (3-D)"),
      Entry<perimeter::PerimeterConfig, perimeter::PerimeterEnv>(
          "perimeter", "N-vs-N perimeter defense: defenders intercept an incoming swarm (2-D)"),
  };
  return entries;
}

const EnvEntry& FindEnv(std::string_view name) {
  std::string known;
  for (const auto& e : EnvRegistry()) {
    if (e.name == name) return e;
    known += (known.empty() ? "" : ", ") + e.name;
  }
  throw Error(fmt::format("unknown env '{}' (known: {})", name, known));
}

BatchedEnv MakeBatchedEnv(std::string_view name, const toml::table& table,
                          const std::string& source, int num_envs, uint64_t seed,
                          ThreadPool* pool) {
  ThrowUnless(num_envs >= 1, "num_envs must be >= 1, got {}", num_envs);
  const EnvEntry& entry = FindEnv(name);
  std::vector<std::unique_ptr<Env>> envs;
  envs.reserve(num_envs);
  for (int e = 0; e < num_envs; ++e) envs.push_back(entry.make(table, source));
  return BatchedEnv(std::move(envs), seed, pool);
}

}  // namespace counterswarm::env
