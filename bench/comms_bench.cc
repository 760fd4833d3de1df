// Suite "comms": radio link rounds per second (counterswarm bench comms).
// One round = every directed link decision of a swarm of N agents spawned uniformly at the
// formation density (0.22 agents/m^2), as RadioModel::Links computes it (spatial hash for
// finite-range models from spatial_hash_min_agents agents up).
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_registry.h"
#include "counterswarm/comms/radio_model.h"

namespace {

using counterswarm::Rng;
using counterswarm::comms::LinkPath;
using counterswarm::comms::LinkSet;
using counterswarm::comms::Vec2;

std::vector<Vec2> Swarm(int n) {
  Rng rng(1);
  const double r = std::sqrt(n / (0.22 * std::numbers::pi));
  std::vector<Vec2> p(n);
  for (auto& q : p) {
    const double rad = r * std::sqrt(rng.Uniform()), a = 2 * std::numbers::pi * rng.Uniform();
    q = Vec2(rad * std::cos(a), rad * std::sin(a));
  }
  return p;
}

void LinkRounds(benchmark::State& state, const std::string& spec, LinkPath path) {
  const int n = static_cast<int>(state.range(0));
  const auto model = counterswarm::comms::MakeRadioModel(counterswarm::comms::ParseRadioSpec(spec));
  const auto p = Swarm(n);
  Rng rng(2);
  LinkSet links;
  int64_t total = 0;
  for (auto _ : state) {
    model->Links(p, rng, &links, path);
    total += links.num_links();
    benchmark::DoNotOptimize(links.num_links());
  }
  state.SetItemsProcessed(state.iterations());  // rounds
  state.counters["links_per_round"] = static_cast<double>(total) / state.iterations();
  state.counters["agents"] = n;
}

counterswarm::bench::RegisterSuite suite("comms", "radio link rounds/s per model at N = 100, 2500", [] {
  for (const char* spec : {"full", "disk:3", "disk:10", "friis_lower", "friis_average",
                           "pister_hack", "k_nearest:6", "log_distance"}) {
    benchmark::RegisterBenchmark((std::string("Links/") + spec).c_str(),
                                 [s = std::string(spec)](benchmark::State& st) {
                                   LinkRounds(st, s, LinkPath::kAuto);
                                 })
        ->Arg(100)
        ->Arg(2500)
        ->Unit(benchmark::kMillisecond);
  }
  // The O(N^2) enumeration for comparison (same links, tested).
  for (const char* spec : {"disk:3", "friis_lower"}) {
    benchmark::RegisterBenchmark((std::string("LinksBruteForce/") + spec).c_str(),
                                 [s = std::string(spec)](benchmark::State& st) {
                                   LinkRounds(st, s, LinkPath::kBruteForce);
                                 })
        ->Arg(2500)
        ->Unit(benchmark::kMillisecond);
  }
});

}  // namespace
