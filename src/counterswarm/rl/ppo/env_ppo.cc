#include "counterswarm/rl/ppo/env_ppo.h"

#include <sstream>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/env/core/batch_buffers.h"
#include "counterswarm/env/registry/env_registry.h"
#include "counterswarm/io/checkpoint.h"
#include "counterswarm/io/run_dir.h"
#include "counterswarm/rl/ppo/perimeter_ppo.h"

namespace counterswarm::rl::ppo {

namespace {

// The sections of a generic train config, env table opaque (the registry validates it).
struct Sections {
  EnvTrainConfig* c;
  template <class V>
  void Visit(V& v) {
    v.Table("env", c->env);
    v.Section("run", c->run);
    v.Section("model", c->model);
    v.Section("ppo", c->ppo);
  }
};

bool HasSets(const env::EnvSpec& spec) {
  for (const auto& f : spec.obs)
    if (f.kind == env::FieldKind::kSet) return true;
  return false;
}

}  // namespace

EnvTrainConfig LoadEnvTrainConfig(const toml::table& table, const std::string& source) {
  EnvTrainConfig c;
  const toml::table* env = table["env"].as_table();
  ThrowUnless(env != nullptr && (*env)["name"].is_string(),
              "{}: the train config needs [env] name = \"<env>\" (one of the envs of "
              "`counterswarm env list`)",
              source);
  c.env_name = (*env)["name"].value_or(std::string());
  toml::table env_table = *env;
  env_table.erase("name");
  // Defaults that depend on the env: without sets, an MLP actor and critic.
  const auto made = env::FindEnv(c.env_name).make(env_table, source);
  if (!HasSets(made->spec())) {
    c.model.embedding.kind = "concat";
    c.model.critic_embedding = "same";
  }
  toml::table rest = table;
  rest.insert_or_assign("env", env_table);
  Sections sections{&c};
  config::Reader reader(rest, source);
  sections.Visit(reader);
  reader.Finish();
  c.run.Validate();
  c.model.Validate();
  c.ppo.Validate();
  return c;
}

std::string EnvTrainConfig::ResolvedToml() const {
  const auto& entry = env::FindEnv(env_name);
  toml::table env_resolved = config::ParseToml(entry.resolve(env, "[env]"), "[env]");
  env_resolved.insert("name", env_name);
  toml::table t;
  t.insert("env", env_resolved);
  t.insert("run", config::ToTable(run));
  t.insert("model", config::ToTable(model));
  t.insert("ppo", config::ToTable(ppo));
  std::ostringstream os;
  os << t << "\n";
  return os.str();
}

PpoEnvAdapter AdapterFor(const std::string& name, const toml::table& env_table,
                         const std::string& source) {
  if (name == "perimeter") {
    return PerimeterAdapter(config::FromTable<env::perimeter::PerimeterConfig>(env_table, source));
  }
  return {};
}

namespace {

PpoSetup SetupOf(const EnvTrainConfig& c) {
  PpoSetup s;
  s.run = c.run;
  s.model = c.model;
  s.ppo = c.ppo;
  s.config_toml = c.ResolvedToml();
  const std::string name = c.env_name;
  const toml::table env = c.env;
  const int num_envs = c.ppo.num_envs;
  s.make_batch = [name, env, num_envs](uint64_t seed, ThreadPool* pool) {
    return env::MakeBatchedEnv(name, env, "[env]", num_envs, seed, pool);
  };
  s.adapter = AdapterFor(c.env_name, c.env, "[env]");
  return s;
}

}  // namespace

TrainSummary TrainEnv(const EnvTrainConfig& config, const std::filesystem::path& out, bool resume,
                      const std::string& command_line, bool show_progress) {
  rl::CheckRunDirectory(out, resume);
  Ppo ppo(SetupOf(config));
  const auto options = PpoTrainerOptions(
      config.run, fmt::format("train {} {}", config.env_name, config.model.embedding.kind),
      ppo.spec().episode_stats, show_progress);
  return TrainPpoRun(ppo, options, config.run, config.ResolvedToml(),
                     {{"env", config.env_name}, {"embedding", config.model.embedding.kind}}, out,
                     resume, command_line);
}

std::vector<env::EpisodeStats> EvaluateEnvPolicy(Policy& policy, int episodes, uint64_t seed) {
  ThrowUnless(episodes >= 1, "--episodes must be >= 1, got {}", episodes);
  ThrowUnless(!policy.env_name().empty(), "evaluation: the policy names no env (load it "
              "from a checkpoint)");
  env::BatchedEnv batch =
      env::MakeBatchedEnv(policy.env_name(), policy.env_config(), "[env]", episodes, seed, nullptr);
  const auto& spec = batch.spec();
  const int64_t rows = batch.num_rows();
  env::BatchStorage rest(spec, episodes, false);
  env::BatchBuffers b = rest.buffers();
  b.obs = policy.Observations(spec, rows);
  std::vector<float> action(static_cast<size_t>(rows) * spec.action.dim);
  batch.Reset(b);
  std::vector<env::EpisodeStats> first(episodes);
  std::vector<uint8_t> have(episodes, 0);
  int remaining = episodes;
  // Every env plays until its first episode ends (auto-reset envs keep stepping, unused).
  for (int64_t t = 0; remaining > 0; ++t) {
    ThrowUnless(t <= 100LL * spec.max_ticks, "evaluation: episodes did not end");
    policy.Act(action);
    batch.Step(action, b);
    for (const auto& e : batch.TakeFinishedEpisodes()) {
      if (have[e.env]) continue;
      have[e.env] = 1;
      first[e.env] = e;
      --remaining;
    }
  }
  return first;
}

}  // namespace counterswarm::rl::ppo
