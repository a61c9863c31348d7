// A whole OET step and a whole start-up, with the shipped configs:
// - BM_OetStep: one run of configs/paint.toml or iron.toml (OET, no DDS)
//   per iteration; its counters are the run's RIT median and mean (the
//   time between motor executions: perceive, localize, evolve, plan the
//   move) and the steps it took, as cgda-host reports them.
// - BM_StartUp: assembling the host from the config (plugins loaded, the
//   world built and checked, every feature's two paths probed), as
//   cgda-host --timings splits it; the process's own loading is
//   farm-bench's to time.
// Run: build/bench/oet_step_bench
#include <string>

#include <benchmark/benchmark.h>

#include "cgda/host.h"
#include "cgda/host_report.h"

namespace {

const std::string kConfigs = std::string(CGDA_SOURCE_DIR) + "/configs/";

void BM_OetStep(benchmark::State& state, const char* config) {
  double median = 0, mean = 0;
  int gaps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    cgda::Host host = cgda::Host::from_config(kConfigs + config);
    state.ResumeTiming();
    const cgda::RunReport report = host.run();
    const cgda::RitStats rit = cgda::rit_stats(report);
    median += rit.median_s;
    mean += rit.mean_s;
    gaps = rit.gaps;
    if (!report.complete) {
      state.SkipWithError("the run did not complete");
      break;
    }
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["rit_median_ms"] = 1e3 * median / runs;
  state.counters["rit_mean_ms"] = 1e3 * mean / runs;
  state.counters["steps"] = gaps;
}
BENCHMARK_CAPTURE(BM_OetStep, paint, "paint.toml")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_OetStep, iron, "iron.toml")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StartUp(benchmark::State& state, const char* config) {
  for (auto _ : state) benchmark::DoNotOptimize(cgda::Host::from_config(kConfigs + config));
}
BENCHMARK_CAPTURE(BM_StartUp, paint, "paint.toml")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_StartUp, iron, "iron.toml")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
