// Mental evaluations per second (docs/algorithms.md §4: one evaluation = reset/sync + one
// move + features): the figure the strategies' speed rests on. Targets on
// the 2-core CI machine (Release): paint >= 20,000/s, iron >= 5,000/s per
// core. Random gene-like targets inside the reach ranges, seeded.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "simbody_simulator.h"

namespace {

constexpr double kDeg = M_PI / 180.0;
const std::filesystem::path kConfigs = std::filesystem::path(CGDA_SOURCE_DIR) / "configs";

std::vector<std::vector<double>> targets(const cgda::sim::SimbodySimulator& sim, int n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> sp(-45, 15), sr(-70, 15), ep(-10, 100);
  std::vector<std::vector<double>> out;
  for (int k = 0; k < n; ++k) {
    std::vector<double> q = sim.joint_positions();
    q[2] = sp(rng) * kDeg, q[3] = sr(rng) * kDeg, q[5] = ep(rng) * kDeg;
    out.push_back(q);
  }
  return out;
}

void evaluations(benchmark::State& state, const char* world) {
  cgda::sim::SimbodySimulator sim(kConfigs / "teo/teo.urdf", kConfigs / "worlds" / world);
  const auto goals = targets(sim, 1024);
  std::vector<double> f(sim.feature_names().size());
  std::size_t k = 0;
  for (auto _ : state) {
    sim.reset();
    sim.move(goals[k++ % goals.size()]);
    sim.features(f);
    benchmark::DoNotOptimize(f.data());
  }
  state.counters["evaluations/s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                       benchmark::Counter::kIsRate);
}

// OET's mental execution syncs to the perceived state before its moves.
void sync_evaluations(benchmark::State& state, const char* world) {
  cgda::sim::SimbodySimulator sim(kConfigs / "teo/teo.urdf", kConfigs / "worlds" / world);
  const auto goals = targets(sim, 1024);
  cgda::SensorData seen = sim.sense_sensors();
  seen.image.reset();
  // What perception infers in paint (painted_area): the wall's cells.
  for (const auto& o : sim.world().objects)
    if (o.type == "paintable_surface") seen.world["painted_cells"] = std::vector<double>(64, 0.0);
  std::vector<double> f(sim.feature_names().size());
  std::size_t k = 0;
  for (auto _ : state) {
    sim.sync(seen);
    sim.move(goals[k++ % goals.size()]);
    sim.features(f);
    benchmark::DoNotOptimize(f.data());
  }
  state.counters["evaluations/s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                       benchmark::Counter::kIsRate);
}

void render(benchmark::State& state) {
  cgda::sim::SimbodySimulator sim(kConfigs / "teo/teo.urdf", kConfigs / "worlds/paint.toml");
  for (auto _ : state) benchmark::DoNotOptimize(sim.sense_sensors().image->rgb.data());
}

BENCHMARK_CAPTURE(evaluations, paint, "paint.toml");
BENCHMARK_CAPTURE(evaluations, iron, "iron.toml");
BENCHMARK_CAPTURE(sync_evaluations, paint, "paint.toml");
BENCHMARK_CAPTURE(sync_evaluations, iron, "iron.toml");
BENCHMARK(render)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
