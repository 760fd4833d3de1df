// The env-core contract (env/core/env.h), checked for EVERY registered env on its default
// config: buffers filled exactly as the spec lays them out, observations inside the
// declared bounds, bit-identical rollouts for 1 and 2 threads, auto-reset handing back the
// final observation, and non-finite actions never reaching the state.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "counterswarm/env/core/batch_buffers.h"
#include "counterswarm/env/registry/env_registry.h"

namespace counterswarm::env {
namespace {

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  BatchedEnv Make(int num_envs, uint64_t seed, ThreadPool* pool = nullptr) {
    return MakeBatchedEnv(GetParam(), toml::table{}, "defaults", num_envs, seed, pool);
  }
};

// Actions in a range a policy would produce (±1.5 × the unit scale), seeded by (t, k).
std::vector<float> Actions(const EnvSpec& spec, int num_envs, int t) {
  std::vector<float> a(static_cast<size_t>(num_envs) * spec.agents_per_env * spec.action.dim);
  Rng rng(static_cast<uint64_t>(t), 99);
  for (size_t k = 0; k < a.size(); ++k) {
    const int c = static_cast<int>(k % spec.action.dim);
    float lo = -1.5f, hi = 1.5f;
    if (!spec.action.low.empty() && std::isfinite(spec.action.low[c])) lo = spec.action.low[c];
    if (!spec.action.high.empty() && std::isfinite(spec.action.high[c])) hi = spec.action.high[c];
    a[k] = static_cast<float>(rng.Uniform(lo, hi));
  }
  return a;
}

void ExpectInBounds(const EnvSpec& spec, const BatchStorage& s, const char* when) {
  for (size_t f = 0; f < spec.obs.size(); ++f) {
    const ObsField& field = spec.obs[f];
    const auto v = s.obs(static_cast<int>(f));
    const int dim = field.feature_dim();
    for (size_t k = 0; k < v.size(); ++k) {
      ASSERT_TRUE(std::isfinite(v[k])) << spec.name << " " << field.name << "[" << k << "] " << when;
      if (field.low.empty()) continue;
      const int c = static_cast<int>(k % dim);
      ASSERT_GE(v[k], field.low[c]) << spec.name << " " << field.name << "[" << k << "] " << when;
      ASSERT_LE(v[k], field.high[c]) << spec.name << " " << field.name << "[" << k << "] " << when;
    }
  }
}

TEST_P(Conformance, ResetFillsEveryDeclaredNumber) {
  BatchedEnv batch = Make(3, 1);
  const EnvSpec& spec = batch.spec();
  EXPECT_EQ(spec.name, GetParam());
  EXPECT_NO_THROW(spec.Validate());
  BatchStorage s(spec, 3);
  // Poison the buffers: after Reset no NaN may remain in any declared slot.
  for (auto& f : s.buffers().obs) std::fill(f.begin(), f.end(), NAN);
  batch.Reset(s.buffers());
  ExpectInBounds(spec, s, "after Reset");
}

TEST_P(Conformance, ObservationsStayInsideTheirBoundsAndEpisodesEnd) {
  BatchedEnv batch = Make(2, 3);
  const EnvSpec& spec = batch.spec();
  BatchStorage s(spec, 2);
  batch.Reset(s.buffers());
  int finished = 0;
  for (int t = 0; t < spec.max_ticks + 1 && finished == 0; ++t) {
    batch.Step(Actions(spec, 2, t), s.buffers());
    ExpectInBounds(spec, s, "after Step");
    for (float r : s.reward()) ASSERT_TRUE(std::isfinite(r));
    finished += static_cast<int>(batch.TakeFinishedEpisodes().size());
  }
  EXPECT_GT(finished, 0) << "no episode ended within max_ticks + 1 ticks";
}

TEST_P(Conformance, SameSeedSameRolloutForOneAndTwoThreads) {
  auto run = [this](int threads, uint64_t seed) {
    ThreadPool pool(threads);
    BatchedEnv batch = Make(4, seed, threads > 1 ? &pool : nullptr);
    BatchStorage s(batch.spec(), 4);
    batch.Reset(s.buffers());
    std::vector<float> trace;
    for (int t = 0; t < 120; ++t) {
      batch.Step(Actions(batch.spec(), 4, t), s.buffers());
      for (size_t f = 0; f < batch.spec().obs.size(); ++f)
        trace.insert(trace.end(), s.obs(f).begin(), s.obs(f).end());
      trace.insert(trace.end(), s.reward().begin(), s.reward().end());
      trace.insert(trace.end(), s.terminated().begin(), s.terminated().end());
      trace.insert(trace.end(), s.truncated().begin(), s.truncated().end());
    }
    return std::make_pair(trace, batch.StateHash());
  };
  const auto one = run(1, 11);
  const auto two = run(2, 11);
  EXPECT_EQ(one.second, two.second);
  EXPECT_TRUE(one.first == two.first);
  EXPECT_NE(one.second, run(1, 12).second);
}

TEST_P(Conformance, AutoResetHandsBackTheFinalObservation) {
  // Env 1 of the batch is mirrored by a lone env seeded Rng(seed, 1) fed the same actions:
  // when its episode ends, the batch's final rows must equal the lone env's observation,
  // and the live rows the lone env's first observation of its next episode.
  constexpr int kEnvs = 2;
  constexpr uint64_t kSeed = 5;
  BatchedEnv batch = Make(kEnvs, kSeed);
  const EnvSpec& spec = batch.spec();
  BatchStorage s(spec, kEnvs);
  batch.Reset(s.buffers());
  std::unique_ptr<Env> lone = FindEnv(GetParam()).make(toml::table{}, "defaults");
  Rng rng(kSeed, 1);
  lone->Reset(rng);
  BatchStorage mine(spec, 1, false);
  const ObsView view = BatchBuffers::EnvView(mine.buffers().obs, spec, 0);
  const size_t per_env_actions = static_cast<size_t>(spec.agents_per_env) * spec.action.dim;
  bool checked = false;
  for (int t = 0; t < spec.max_ticks + 1 && !checked; ++t) {
    const auto actions = Actions(spec, kEnvs, t);
    batch.Step(actions, s.buffers());
    const StepOutcome o = lone->Step(std::span<const float>(actions).subspan(per_env_actions,
                                                                             per_env_actions));
    ASSERT_EQ(s.terminated()[1] != 0, o.terminated) << "tick " << t;
    ASSERT_EQ(s.truncated()[1] != 0, o.truncated) << "tick " << t;
    if (!o.terminated && !o.truncated) continue;
    lone->WriteObservation(view);
    for (size_t f = 0; f < spec.obs.size(); ++f) {
      const size_t n = spec.agents_per_env * spec.obs[f].size();
      const auto fin = s.final_obs(static_cast<int>(f)).subspan(n, n);
      EXPECT_TRUE(std::equal(fin.begin(), fin.end(), mine.obs(f).begin()))
          << spec.obs[f].name << " (final)";
    }
    lone->Reset(rng);
    lone->WriteObservation(view);
    for (size_t f = 0; f < spec.obs.size(); ++f) {
      const size_t n = spec.agents_per_env * spec.obs[f].size();
      const auto live = s.obs(static_cast<int>(f)).subspan(n, n);
      EXPECT_TRUE(std::equal(live.begin(), live.end(), mine.obs(f).begin()))
          << spec.obs[f].name << " (first of the next episode)";
    }
    checked = true;
  }
  EXPECT_TRUE(checked) << "env 1's episode never ended";
}

TEST_P(Conformance, NonFiniteActionsNeverReachTheState) {
  BatchedEnv batch = Make(2, 1);
  const EnvSpec& spec = batch.spec();
  BatchStorage s(spec, 2);
  batch.Reset(s.buffers());
  std::vector<float> bad = Actions(spec, 2, 0);
  for (size_t k = 0; k < bad.size(); ++k)
    bad[k] = k % 3 == 0 ? NAN : (k % 3 == 1 ? std::numeric_limits<float>::infinity() : bad[k]);
  for (int t = 0; t < 20; ++t) {
    batch.Step(bad, s.buffers());
    ExpectInBounds(spec, s, "after NaN actions");
    for (float r : s.reward()) ASSERT_TRUE(std::isfinite(r));
  }
  EXPECT_GT(batch.sanitized_actions(), 0);
}

TEST(EnvRegistry, UnknownNamesAreClearErrors) {
  try {
    FindEnv("warp");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown env 'warp' (known: "), std::string::npos);
  }
  toml::table bad;
  bad.insert("num_defendrs", 3);
  EXPECT_THROW(MakeBatchedEnv("perimeter", bad, "test.toml", 1, 1), Error);
}

std::vector<std::string> RegisteredNames() {
  std::vector<std::string> names;
  for (const auto& e : EnvRegistry()) names.push_back(e.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllRegisteredEnvs, Conformance, ::testing::ValuesIn(RegisteredNames()),
                         [](const auto& test) { return test.param; });

}  // namespace
}  // namespace counterswarm::env
