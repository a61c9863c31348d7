// What one OET (and IET) evaluation costs with the real mental simulator:
// each candidate runs on a clone of the synced state, against resetting one
// simulator to its initial state (FTE, IE). Uses the simbody plugin and the
// paint world of configs/paint.toml. Run: build/bench/oet_bench
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "cgda/config.h"
#include "cgda/genes.h"
#include "cgda/plugin.h"
#include "cgda/strategy.h"

namespace {

struct Setup {
  Setup() {
    config = cgda::Config::load(std::string(CGDA_SOURCE_DIR) + "/configs/paint.toml");
    const auto table = config.section("simulator");
    simulator = cgda::PluginLoader({CGDA_PLUGIN_DIR}).create<cgda::Simulator>(table.get_string("plugin"), table);
    genes = cgda::GeneMap(config.section("genes"), simulator->joint_names());
    features = simulator->feature_names();
    std::mt19937_64 rng(1);
    const auto b = genes.bounds();
    for (int k = 0; k < 64; ++k) {
      std::vector<double> g(static_cast<std::size_t>(genes.size()));
      for (int i = 0; i < genes.size(); ++i)
        g[static_cast<std::size_t>(i)] = std::uniform_real_distribution<double>(b.lower[i], b.upper[i])(rng);
      candidates.push_back(g);
    }
  }
  cgda::Config config;
  std::shared_ptr<cgda::Simulator> simulator;
  cgda::GeneMap genes;
  std::vector<std::string> features;
  std::vector<std::vector<double>> candidates;
};

Setup& setup() {
  static Setup s;
  return s;
}

// OET/IET: a clone of the synced (or prefix) state per candidate.
void BM_CandidateOnAClone(benchmark::State& state) {
  auto& s = setup();
  std::size_t k = 0;
  for (auto _ : state) {
    cgda::MentalExecution m(std::shared_ptr<cgda::Simulator>(s.simulator->clone()), s.features);
    benchmark::DoNotOptimize(m.move(s.genes, s.candidates[k++ % s.candidates.size()]));
  }
}
BENCHMARK(BM_CandidateOnAClone)->Unit(benchmark::kMicrosecond);

// FTE/IE: one simulator reset to its initial state per candidate.
void BM_CandidateAfterReset(benchmark::State& state) {
  auto& s = setup();
  cgda::MentalExecution m(std::shared_ptr<cgda::Simulator>(s.simulator->clone()), s.features);
  std::size_t k = 0;
  for (auto _ : state) {
    m.simulator().reset();
    benchmark::DoNotOptimize(m.move(s.genes, s.candidates[k++ % s.candidates.size()]));
  }
}
BENCHMARK(BM_CandidateAfterReset)->Unit(benchmark::kMicrosecond);

// The alternative for OET: re-sync one simulator to the perception per
// candidate (exact only if sync() overwrites every bit of state).
void BM_CandidateAfterSync(benchmark::State& state) {
  auto& s = setup();
  cgda::MentalExecution m(std::shared_ptr<cgda::Simulator>(s.simulator->clone()), s.features);
  cgda::SensorData perceived = s.simulator->sense_sensors();
  perceived.image.reset();
  std::size_t k = 0;
  for (auto _ : state) {
    m.simulator().sync(perceived);
    benchmark::DoNotOptimize(m.move(s.genes, s.candidates[k++ % s.candidates.size()]));
  }
}
BENCHMARK(BM_CandidateAfterSync)->Unit(benchmark::kMicrosecond);

// What OET and IET do: one candidate simulator, restarted from the synced
// one before every candidate (Simulator::copy_state_from, exact by design).
void BM_CandidateAfterCopyState(benchmark::State& state) {
  auto& s = setup();
  cgda::MentalExecution origin(std::shared_ptr<cgda::Simulator>(s.simulator->clone()), s.features);
  std::unique_ptr<cgda::MentalExecution> m;
  std::size_t k = 0;
  for (auto _ : state) {
    auto& candidate = cgda::MentalExecution::restart(m, origin);
    benchmark::DoNotOptimize(candidate.move(s.genes, s.candidates[k++ % s.candidates.size()]));
  }
}
BENCHMARK(BM_CandidateAfterCopyState)->Unit(benchmark::kMicrosecond);

// The clone alone: the price of not replaying the prefix.
void BM_Clone(benchmark::State& state) {
  auto& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(s.simulator->clone());
}
BENCHMARK(BM_Clone)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
