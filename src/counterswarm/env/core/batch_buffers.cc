#include "counterswarm/env/core/batch_buffers.h"

#include <fmt/format.h>

#include "counterswarm/common/check.h"

namespace counterswarm::env {

void ObsView::Check(const EnvSpec& spec) const {
  ThrowUnless(num_fields == static_cast<int>(spec.obs.size()),
              "observation view for env '{}' has {} fields, the spec has {}", spec.name,
              num_fields, spec.obs.size());
  for (int f = 0; f < num_fields; ++f) {
    const int64_t want = spec.agents_per_env * spec.obs[f].size();
    ThrowUnless(static_cast<int64_t>(field[f].size()) == want,
                "observation view for env '{}': field '{}' holds {} floats, expected {} "
                "({} agents x {})",
                spec.name, spec.obs[f].name, field[f].size(), want, spec.agents_per_env,
                spec.obs[f].size());
  }
}

ObsView BatchBuffers::EnvView(const std::vector<std::span<float>>& fields, const EnvSpec& spec,
                              int e) {
  ObsView v;
  v.num_fields = static_cast<int>(fields.size());
  for (size_t f = 0; f < fields.size(); ++f) {
    const size_t n = static_cast<size_t>(spec.agents_per_env * spec.obs[f].size());
    v.field[f] = fields[f].subspan(static_cast<size_t>(e) * n, n);
  }
  return v;
}

namespace {

void CheckFields(const EnvSpec& spec, int num_envs, const std::vector<std::span<float>>& fields,
                 const char* what) {
  ThrowUnless(fields.size() == spec.obs.size(), "{} buffers for env '{}': {} given, {} fields",
              what, spec.name, fields.size(), spec.obs.size());
  for (size_t f = 0; f < fields.size(); ++f) {
    const int64_t want = int64_t{num_envs} * spec.agents_per_env * spec.obs[f].size();
    ThrowUnless(static_cast<int64_t>(fields[f].size()) == want,
                "{} buffer '{}' of env '{}' holds {} floats, expected {} ({} envs x {} agents x "
                "{})",
                what, spec.obs[f].name, spec.name, fields[f].size(), want, num_envs,
                spec.agents_per_env, spec.obs[f].size());
  }
}

}  // namespace

void CheckBuffers(const EnvSpec& spec, int num_envs, const BatchBuffers& b) {
  ThrowUnless(static_cast<int>(spec.obs.size()) <= ObsView::kMaxFields,
              "env '{}' has {} observation fields; at most {} are supported", spec.name,
              spec.obs.size(), ObsView::kMaxFields);
  CheckFields(spec, num_envs, b.obs, "observation");
  if (!b.final_obs.empty()) CheckFields(spec, num_envs, b.final_obs, "final observation");
  const int64_t rows = int64_t{num_envs} * spec.agents_per_env;
  ThrowUnless(static_cast<int64_t>(b.reward.size()) == rows,
              "reward buffer of env '{}' holds {} floats, expected {} ({} envs x {} agents)",
              spec.name, b.reward.size(), rows, num_envs, spec.agents_per_env);
  ThrowUnless(static_cast<int>(b.terminated.size()) == num_envs &&
                  static_cast<int>(b.truncated.size()) == num_envs,
              "terminated/truncated buffers of env '{}' hold {}/{} flags, expected {} (one per env)",
              spec.name, b.terminated.size(), b.truncated.size(), num_envs);
}

BatchStorage::BatchStorage(const EnvSpec& spec, int num_envs, bool with_final_obs) {
  const int64_t rows = int64_t{num_envs} * spec.agents_per_env;
  for (const auto& f : spec.obs) {
    obs_.emplace_back(rows * f.size(), 0.f);
    if (with_final_obs) final_.emplace_back(rows * f.size(), 0.f);
  }
  reward_.assign(rows, 0.f);
  terminated_.assign(num_envs, 0);
  truncated_.assign(num_envs, 0);
  for (auto& v : obs_) buffers_.obs.emplace_back(v);
  for (auto& v : final_) buffers_.final_obs.emplace_back(v);
  buffers_.reward = reward_;
  buffers_.terminated = terminated_;
  buffers_.truncated = truncated_;
}

}  // namespace counterswarm::env
