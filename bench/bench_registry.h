// Benchmark suites: Google Benchmark programs that `counterswarm bench NAME` runs.
// Each bench/<name>_bench.cc registers one suite with a static RegisterSuite; the suite's
// function registers its benchmarks (benchmark::RegisterBenchmark) when it is selected, so
// only the chosen suite runs. bench/ is an OBJECT library so no registration is dropped by
// the linker.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace counterswarm::bench {

struct Suite {
  std::string name;
  std::string description;
  std::function<void()> register_benchmarks;
};

std::vector<Suite>& Suites();

struct RegisterSuite {
  RegisterSuite(std::string name, std::string description, std::function<void()> fn) {
    Suites().push_back({std::move(name), std::move(description), std::move(fn)});
  }
};

/// Runs suite `name` with Google Benchmark flags `args` (e.g. --benchmark_filter=...,
/// --benchmark_format=json); returns the process exit code.
int RunSuite(const std::string& name, const std::vector<std::string>& args);

}  // namespace counterswarm::bench
