#include "differential_evolution.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda::de {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void DifferentialEvolution::Options::visit(Keys& keys) {
  // At least a target and three distinct donors.
  // At most 10000: the stop is checked between generations, so that one
  // generation's mental evaluations stay short.
  keys("population", population, "individuals (a target and three distinct donors)", {.min = 4, .max = 10000});
  keys("differential_weight", differential_weight, "F, the weight of the difference vector", {.max = 2, .above = 0});
  keys("crossover_probability", crossover_probability, "CR, the binomial crossover probability", {.min = 0, .max = 1});
}

DifferentialEvolution::DifferentialEvolution(const Config& config) : options_(read_keys<Options>(config)) {}

PluginDescription DifferentialEvolution::describe() {
  return {"Differential Evolution (DE/rand/1/bin): each target against a mutant of three distinct donors",
          declared_keys<Options>(), {}};
}

void DifferentialEvolution::start(const Bounds& bounds, std::uint64_t seed) {
  require(bounds.size() >= 1 && bounds.upper.size() == bounds.lower.size(),
          fmt::format("de: bounds: expected lower and upper of the same size >= 1, found {} and {}",
                      bounds.lower.size(), bounds.upper.size()));
  for (int i = 0; i < bounds.size(); ++i) {
    const double lo = bounds.lower[i], hi = bounds.upper[i];
    require(std::isfinite(lo) && std::isfinite(hi) && lo <= hi,
            fmt::format("de: bounds of gene {}: expected finite lower <= upper, found [{}, {}]", i, lo, hi));
  }
  bounds_ = bounds;
  rng_.seed(seed);
  started_ = true;
  initialise();
  retarget(false);
}

void DifferentialEvolution::initialise() {
  population_.assign(static_cast<std::size_t>(options_.population), Eigen::VectorXd(bounds_.size()));
  std::uniform_real_distribution<double> u(0, 1);
  for (auto& x : population_)
    for (int i = 0; i < bounds_.size(); ++i)
      x[i] = bounds_.lower[i] + (bounds_.upper[i] - bounds_.lower[i]) * u(rng_);
}

void DifferentialEvolution::retarget(bool reinitialise) {
  require(started_, "de: retarget() before start()");
  if (reinitialise) initialise();
  fitness_.assign(population_.size(), kInf);
  evaluate_all_ = true;
  pending_ = false;
  reset_generations(population_.front());
}

const std::vector<Eigen::VectorXd>& DifferentialEvolution::ask() {
  require(started_, "de: ask() before start()");
  if (pending_) return candidates_;
  if (evaluate_all_) {
    candidates_ = population_;
  } else {
    make_trials();
  }
  pending_ = true;
  return candidates_;
}

void DifferentialEvolution::make_trials() {
  const int np = options_.population, d = bounds_.size();
  std::uniform_int_distribution<int> pick(0, np - 1);
  std::uniform_int_distribution<int> pick_gene(0, d - 1);
  std::uniform_real_distribution<double> u(0, 1);
  candidates_.resize(static_cast<std::size_t>(np));
  for (int i = 0; i < np; ++i) {
    // Three donors distinct from each other and from the target.
    int r[3];
    for (int k = 0; k < 3; ++k) {
      do r[k] = pick(rng_);
      while (r[k] == i || (k > 0 && r[k] == r[0]) || (k > 1 && r[k] == r[1]));
    }
    const auto& base = population_[static_cast<std::size_t>(r[0])];
    const auto& x1 = population_[static_cast<std::size_t>(r[1])];
    const auto& x2 = population_[static_cast<std::size_t>(r[2])];
    const auto& target = population_[static_cast<std::size_t>(i)];
    auto& trial = candidates_[static_cast<std::size_t>(i)];
    trial = target;
    const int forced = pick_gene(rng_);  // binomial crossover takes at least one mutant gene
    for (int j = 0; j < d; ++j) {
      if (j != forced && u(rng_) >= options_.crossover_probability) continue;
      double v = base[j] + options_.differential_weight * (x1[j] - x2[j]);
      if (v < bounds_.lower[j]) v = 0.5 * (base[j] + bounds_.lower[j]);
      if (v > bounds_.upper[j]) v = 0.5 * (base[j] + bounds_.upper[j]);
      trial[j] = v;
    }
  }
}

void DifferentialEvolution::tell(std::span<const double> fitness) {
  require(pending_, "de: tell() without a pending ask()");
  require(fitness.size() == candidates_.size(),
          fmt::format("de: tell(): expected {} fitness values, found {}", candidates_.size(), fitness.size()));
  for (std::size_t i = 0; i < fitness.size(); ++i)
    require(std::isfinite(fitness[i]), fmt::format("de: tell(): fitness {} is not finite ({})", i, fitness[i]));
  pending_ = false;
  if (evaluate_all_) {
    std::copy(fitness.begin(), fitness.end(), fitness_.begin());
    evaluate_all_ = false;
  } else {
    // Greedy one-to-one selection; ties go to the trial so the population
    // can drift across plateaus.
    for (std::size_t i = 0; i < fitness.size(); ++i)
      if (fitness[i] <= fitness_[i]) {
        population_[i] = candidates_[i];
        fitness_[i] = fitness[i];
      }
    ++generation_;
  }
  end_generation(population_, fitness_);
}

}  // namespace cgda::de
