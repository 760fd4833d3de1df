#include "counterswarm/env/core/env_spec.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "counterswarm/common/check.h"

namespace counterswarm::env {

const char* FieldKindName(FieldKind kind) {
  switch (kind) {
    case FieldKind::kVector: return "vector";
    case FieldKind::kSet: return "set";
    case FieldKind::kMask: return "mask";
  }
  return "?";
}

int64_t ObsField::size() const {
  int64_t n = 1;
  for (int d : shape) n *= d;
  return n;
}

int EnvSpec::FindField(std::string_view field) const {
  for (size_t i = 0; i < obs.size(); ++i)
    if (obs[i].name == field) return static_cast<int>(i);
  return -1;
}

int EnvSpec::FieldIndex(std::string_view field) const {
  const int i = FindField(field);
  if (i < 0) {
    std::string known;
    for (const auto& f : obs) known += (known.empty() ? "" : ", ") + f.name;
    throw Error(fmt::format("env '{}' has no observation field '{}' (fields: {})", name, field,
                            known));
  }
  return i;
}

int64_t EnvSpec::obs_numbers() const {
  int64_t n = 0;
  for (const auto& f : obs) n += f.size();
  return n;
}

void EnvSpec::Validate() const {
  ThrowUnless(!name.empty(), "env spec: empty name");
  ThrowUnless(agents_per_env >= 1, "env '{}': agents_per_env must be >= 1, got {}", name,
              agents_per_env);
  ThrowUnless(static_cast<int>(team_of.size()) == agents_per_env,
              "env '{}': team_of has {} entries for {} agents", name, team_of.size(),
              agents_per_env);
  for (int t : team_of)
    ThrowUnless(t >= 0 && t < static_cast<int>(teams.size()),
                "env '{}': team index {} outside the {} teams", name, t, teams.size());
  ThrowUnless(!obs.empty(), "env '{}': no observation fields", name);
  for (const auto& f : obs) {
    ThrowUnless(FindField(f.name) == &f - obs.data(), "env '{}': field '{}' declared twice", name,
                f.name);
    const size_t rank = f.kind == FieldKind::kSet ? 2 : 1;
    ThrowUnless(f.shape.size() == rank, "env '{}': {} field '{}' must have rank {}, got {}", name,
                FieldKindName(f.kind), f.name, rank, f.shape.size());
    for (int d : f.shape)
      ThrowUnless(d >= 0, "env '{}': field '{}' has a negative dimension", name, f.name);
    ThrowUnless(f.low.size() == f.high.size() &&
                    (f.low.empty() || static_cast<int>(f.low.size()) == f.feature_dim()),
                "env '{}': field '{}' needs 0 or {} bounds, got {} low and {} high", name, f.name,
                f.feature_dim(), f.low.size(), f.high.size());
    for (size_t k = 0; k < f.low.size(); ++k)
      ThrowUnless(f.low[k] <= f.high[k], "env '{}': field '{}' bound {} has low > high", name,
                  f.name, k);
    if (f.kind == FieldKind::kSet) {
      const int m = FindField(f.mask);
      ThrowUnless(m >= 0, "env '{}': set '{}' names mask '{}', which is not a field", name, f.name,
                  f.mask);
      ThrowUnless(obs[m].kind == FieldKind::kMask && obs[m].shape[0] == f.shape[0],
                  "env '{}': mask '{}' of set '{}' must be a mask field of {} slots", name, f.mask,
                  f.name, f.shape[0]);
    }
  }
  ThrowUnless(action.dim >= 1, "env '{}': action dim must be >= 1, got {}", name, action.dim);
  ThrowUnless(action.low.size() == action.high.size() &&
                  (action.low.empty() || static_cast<int>(action.low.size()) == action.dim),
              "env '{}': the action needs 0 or {} bounds", name, action.dim);
  ThrowUnless(dt_s > 0, "env '{}': dt_s must be > 0", name);
  ThrowUnless(max_ticks >= 1, "env '{}': max_ticks must be >= 1", name);
}

bool EnvSpec::SameLayout(const EnvSpec& o) const {
  if (agents_per_env != o.agents_per_env || obs.size() != o.obs.size() ||
      action.dim != o.action.dim)
    return false;
  for (size_t i = 0; i < obs.size(); ++i)
    if (obs[i].kind != o.obs[i].kind || obs[i].shape != o.obs[i].shape) return false;
  return true;
}

namespace {

std::string Shape(const std::vector<int>& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) out += (i ? " x " : "") + std::to_string(s[i]);
  return out;
}

std::string Number(float v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:g}", v);
}

std::string Bounds(const std::vector<float>& low, const std::vector<float>& high) {
  if (low.empty()) return "unbounded";
  bool same = true;
  for (size_t k = 1; k < low.size(); ++k) same &= low[k] == low[0] && high[k] == high[0];
  if (same) return fmt::format("[{}, {}]", Number(low[0]), Number(high[0]));
  std::string out;
  for (size_t k = 0; k < low.size(); ++k)
    out += fmt::format("{}[{}, {}]", k ? " " : "", Number(low[k]), Number(high[k]));
  return out;
}

}  // namespace

std::string EnvSpec::Card() const {
  std::string out = fmt::format("env {}\n  {}\n\n", name, description);
  std::string team_list;
  for (size_t t = 0; t < teams.size(); ++t) {
    int n = 0;
    for (int x : team_of) n += x == static_cast<int>(t);
    team_list += fmt::format("{}{} ({} agent{})", t ? ", " : "", teams[t], n, n == 1 ? "" : "s");
  }
  out += fmt::format("agents per env: {}   teams: {}\n", agents_per_env, team_list);
  out += fmt::format("tick: {:g} s   time limit: {} ticks ({:g} s)\n\n", dt_s, max_ticks,
                     dt_s * max_ticks);
  out += fmt::format("observation per agent ({} numbers, float32):\n", obs_numbers());
  out += fmt::format("  {:<12} {:<6} {:<9} {:<22} {:<14} {}\n", "field", "kind", "shape",
                     "bounds", "unit", "description");
  for (const auto& f : obs) {
    std::string desc = f.description;
    if (f.kind == FieldKind::kSet) desc += fmt::format(" [{}; mask {}]", f.role, f.mask);
    out += fmt::format("  {:<12} {:<6} {:<9} {:<22} {:<14} {}\n", f.name, FieldKindName(f.kind),
                       Shape(f.shape), Bounds(f.low, f.high), f.unit, desc);
  }
  out += fmt::format("\naction per agent: float32 x {}   bounds {}   unit {}\n  {}\n", action.dim,
                     Bounds(action.low, action.high), action.unit, action.description);
  out += fmt::format("\nrewards:\n  {}\nterminations:\n  {}\n", rewards, terminations);
  if (!episode_stats.empty()) {
    std::string s;
    for (const auto& n : episode_stats) s += (s.empty() ? "" : ", ") + n;
    out += fmt::format("episode statistics: team_reward, length, win, loss, {}\n", s);
  }
  return out;
}

}  // namespace counterswarm::env
