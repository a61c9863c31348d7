// What [optimizer] threads buys: a whole FTE plan and its motor execution
// on iron with DE (configs/iron.toml, strategy fte, optimizer de), on 1 and
// 2 threads. DE asks for its whole population at once, so each generation's
// candidates are shared out among the threads (cgda/evolution.h,
// BatchEvaluator); the run is the same on every count, which the benchmark
// checks. Wall time, not the main thread's CPU time. Run:
//   build/bench/fte_bench
#include <optional>
#include <string>

#include <benchmark/benchmark.h>

#include "cgda/host.h"

namespace {

cgda::Host iron_fte_de(int threads, int population) {
  cgda::HostOptions options;
  options.overrides = {"strategy.plugin=fte", "optimizer.plugin=de", "optimizer.threads=" + std::to_string(threads),
                       "optimizer.population=" + std::to_string(population)};
  return cgda::Host::from_config(std::string(CGDA_SOURCE_DIR) + "/configs/iron.toml", options);
}

void BM_IronFteDe(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0)), population = static_cast<int>(state.range(1));
  // The reference: the same run on one thread.
  const std::optional<double> serial = iron_fte_de(1, population).run().discrepancy;
  long evaluations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    cgda::Host host = iron_fte_de(threads, population);  // start-up is not what is measured
    state.ResumeTiming();
    const cgda::RunReport report = host.run();
    evaluations = report.evaluations;
    if (report.discrepancy != serial) {
      state.SkipWithError("the run differs from the one on one thread");
      break;
    }
  }
  state.counters["evaluations"] = static_cast<double>(evaluations);
  state.counters["evaluations/s"] =
      benchmark::Counter(static_cast<double>(evaluations) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
// {threads, DE population}: iron.toml's 10, and a larger one.
BENCHMARK(BM_IronFteDe)
    ->ArgsProduct({{1, 2}, {10, 40}})
    ->ArgNames({"threads", "population"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
