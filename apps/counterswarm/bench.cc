// `counterswarm bench NAME [-- google-benchmark flags]`: throughput figures of the
// simulators and trainers (bench/). Every suite in bench/ becomes one subcommand.
#include "bench_registry.h"
#include "command.h"

namespace counterswarm::app {
namespace {

// Google Benchmark prints "***WARNING*** Library was built as DEBUG. Timings may be
// affected." because Debian's libbenchmark package is built without NDEBUG; it is about that
// library, not about counterswarm (built Release). Said in --help so nobody hunts for it.
constexpr const char* kDebugLineNote =
    "Note: Google Benchmark's \"Library was built as DEBUG\" warning refers to Debian's "
    "libbenchmark package, not to this binary (built Release: -O3, asserts off); the "
    "timings are of our release code.";

void SetupBench(CLI::App& bench) {
  bench.require_subcommand(1);
  bench.footer(kDebugLineNote);
  for (const auto& suite : counterswarm::bench::Suites()) {
    CLI::App* sub = bench.add_subcommand(suite.name, suite.description);
    sub->footer(kDebugLineNote);
    auto args = std::make_shared<std::vector<std::string>>();
    sub->add_option("benchmark_flags", *args,
                    "Google Benchmark flags after --, e.g. -- --benchmark_format=json "
                    "--benchmark_filter=Cascade --benchmark_out=bench.json")
        ->default_str("none");
    const std::string name = suite.name;
    sub->callback([name, args] {
      const int rc = counterswarm::bench::RunSuite(name, *args);
      if (rc != 0) throw CLI::RuntimeError(rc);
    });
  }
}

RegisterCommand bench_command("", "bench", "Throughput benchmarks (Google Benchmark)", SetupBench);

}  // namespace
}  // namespace counterswarm::app
