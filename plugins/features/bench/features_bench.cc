// What the painted_area detector costs on a frame of the shipped paint
// world (configs/worlds/paint.toml: 320 x 240, noise 12) and on the same
// world at 640 x 480, as a real camera's frame would be: on the wall's
// region (what the feature does) and on the whole frame (the reference
// path, the same cells). Run: build/bench/features_bench
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <benchmark/benchmark.h>

#include "painted_area.h"
#include "simbody_simulator.h"

namespace {

const std::filesystem::path kConfigs = std::filesystem::path(CGDA_SOURCE_DIR) / "configs";

// The paint world with a camera of `width` x `height`, in a scratch folder.
std::filesystem::path paint_world(int width, int height) {
  std::ifstream in(kConfigs / "worlds/paint.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string from = "width = 320\nheight = 240";
  s.replace(s.find(from), from.size(), "width = " + std::to_string(width) + "\nheight = " + std::to_string(height));
  const auto dir = std::filesystem::temp_directory_path() / "cgda_features_bench";
  std::filesystem::create_directories(dir);
  const auto file = dir / ("paint-" + std::to_string(width) + ".toml");
  std::ofstream(file) << s;
  return file;
}

void BM_PaintedCells(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const bool whole_frame = state.range(1) != 0;
  cgda::sim::SimbodySimulator sim(kConfigs / "teo/teo.urdf", paint_world(width, width * 3 / 4));
  const cgda::SensorData seen = sim.sense_sensors();
  const cgda::features::PaintedArea feature(cgda::features::PaintedAreaOptions{});
  for (auto _ : state) benchmark::DoNotOptimize(feature.painted_cells(*seen.image, whole_frame));
}
BENCHMARK(BM_PaintedCells)
    ->ArgsProduct({{320, 640}, {0, 1}})
    ->ArgNames({"width", "whole_frame"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
