#include "bench_registry.h"

#include <benchmark/benchmark.h>

#include "counterswarm/common/check.h"

namespace counterswarm::bench {

std::vector<Suite>& Suites() {
  static std::vector<Suite> suites;
  return suites;
}

int RunSuite(const std::string& name, const std::vector<std::string>& args) {
  const Suite* suite = nullptr;
  std::string known;
  for (const auto& s : Suites()) {
    if (s.name == name) suite = &s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  ThrowUnless(suite != nullptr, "unknown benchmark suite '{}' (expected one of: {})", name, known);
  suite->register_benchmarks();
  std::vector<std::string> storage = {"counterswarm-bench-" + name};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  int argc = static_cast<int>(argv.size());
  benchmark::Initialize(&argc, argv.data());
  ThrowUnless(!benchmark::ReportUnrecognizedArguments(argc, argv.data()),
              "unrecognized benchmark arguments (see --help of Google Benchmark)");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace counterswarm::bench
