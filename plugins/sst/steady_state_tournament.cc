#include "steady_state_tournament.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda::sst {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxPopulation = 1000000;

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The same checks for both constructors; `fail(key, message)` says where.
template <class Fail>
void validate(const Parameters& p, Fail&& fail) {
  if (p.population < 2)
    fail("population", fmt::format("expected an integer >= 2 (a tournament needs individuals), found {}",
                                   p.population));
  if (p.tournament < 3 || p.tournament > p.population)
    fail("tournament", fmt::format("expected an integer in [3, population = {}] (two parents and the one their "
                                   "child replaces), found {}",
                                   p.population, p.tournament));
  if (!(p.mutation_probability >= 0 && p.mutation_probability <= 1))
    fail("mutation_probability", fmt::format("expected a probability in [0, 1], found {}", p.mutation_probability));
  if (p.crossovers.empty())
    fail("crossovers", fmt::format("expected at least one operator of: {}", joined(crossover_names())));
  if (!(p.crossover.sbx_eta >= 0 && std::isfinite(p.crossover.sbx_eta)))
    fail("sbx_eta", fmt::format("expected a finite number >= 0, found {}", p.crossover.sbx_eta));
  for (const auto& [key, v] : {std::pair{"blx_alpha", p.crossover.blx_alpha},
                               std::pair{"blx_ab_alpha", p.crossover.blx_ab_alpha},
                               std::pair{"blx_ab_beta", p.crossover.blx_ab_beta}})
    if (!(v >= 0 && std::isfinite(v))) fail(key, fmt::format("expected a finite number >= 0, found {}", v));
}

Parameters read(const Config& config) {
  Parameters p;
  const auto fail = [&](std::string_view key, const std::string& what) { config.fail(key, what); };
  // Range-checked before narrowing (4294967306 is no population of 10).
  p.population = config.get_int_as<int>("population", 10, 2, kMaxPopulation);
  p.tournament = config.get_int_as<int>("tournament", 3, 3, kMaxPopulation);
  p.mutation_probability = config.get_number("mutation_probability", 0.6);
  if (config.has("crossovers")) {
    p.crossovers.clear();
    const auto names = config.get_strings("crossovers");
    for (std::size_t i = 0; i < names.size(); ++i) {
      Crossover op;
      if (!parse_crossover(names[i], &op))
        fail(fmt::format("crossovers[{}]", i),
             fmt::format("expected one of {}, found \"{}\"", joined(crossover_names()), names[i]));
      if (std::find(p.crossovers.begin(), p.crossovers.end(), op) != p.crossovers.end())
        fail(fmt::format("crossovers[{}]", i), fmt::format("operator \"{}\" is listed twice", names[i]));
      p.crossovers.push_back(op);
    }
  }
  p.crossover.sbx_eta = config.get_number("sbx_eta", p.crossover.sbx_eta);
  p.crossover.blx_alpha = config.get_number("blx_alpha", p.crossover.blx_alpha);
  p.crossover.blx_ab_alpha = config.get_number("blx_ab_alpha", p.crossover.blx_ab_alpha);
  p.crossover.blx_ab_beta = config.get_number("blx_ab_beta", p.crossover.blx_ab_beta);
  validate(p, fail);
  return p;
}

}  // namespace

SteadyStateTournament::SteadyStateTournament(const Config& config) : parameters_(read(config)) {}

PluginDescription SteadyStateTournament::describe() {
  return {"Steady State Tournament (docs/algorithms.md §5): the best of a random tournament breed a child that replaces its worst",
          {
              {"population", "integer", "10", "", "individuals (the paper's 10), 2 to 1000000", false},
              {"tournament", "integer", "3", "",
               "tournament size, 3 to `population` (two parents and the one their child replaces)", false},
              {"mutation_probability", "number", "0.6", "", "probability that a child is mutated, in [0, 1]", false},
              {"crossovers", "strings", "", "",
               "the crossover operators to pick from (default: all twelve): " + joined(crossover_names()), false},
              {"sbx_eta", "number", "1", "", "SBX distribution index η", false},
              {"blx_alpha", "number", "0.5", "", "BLX-α: extension α of the parents' interval", false},
              {"blx_ab_alpha", "number", "0.75", "", "BLX-α-β: extension beyond the better parent", false},
              {"blx_ab_beta", "number", "0.25", "", "BLX-α-β: extension beyond the worse parent", false},
          },
          {}};
}

SteadyStateTournament::SteadyStateTournament(Parameters parameters) : parameters_(std::move(parameters)) {
  validate(parameters_, [](std::string_view key, const std::string& what) {
    throw Error(fmt::format("sst: '{}': {}", key, what));
  });
}

void SteadyStateTournament::start(const Bounds& bounds, std::uint64_t seed) {
  require(bounds.size() >= 1 && bounds.upper.size() == bounds.lower.size(),
          fmt::format("sst: bounds: expected lower and upper of the same size >= 1, found {} and {}",
                      bounds.lower.size(), bounds.upper.size()));
  for (int i = 0; i < bounds.size(); ++i) {
    const double lo = bounds.lower[i], hi = bounds.upper[i];
    require(std::isfinite(lo) && std::isfinite(hi),
            fmt::format("sst: bounds of gene {}: expected finite numbers, found [{}, {}]", i, lo, hi));
    require(lo <= hi, fmt::format("sst: bounds of gene {}: expected lower <= upper, found [{}, {}]", i, lo, hi));
  }
  bounds_ = bounds;
  rng_.seed(seed);
  started_ = true;
  initialise();
  retarget(false);
}

void SteadyStateTournament::initialise() {
  population_.assign(static_cast<std::size_t>(parameters_.population), Eigen::VectorXd(bounds_.size()));
  for (auto& individual : population_)
    for (int i = 0; i < bounds_.size(); ++i)
      individual[i] = bounds_.lower[i] +
                      (bounds_.upper[i] - bounds_.lower[i]) * std::uniform_real_distribution<double>(0, 1)(rng_);
}

void SteadyStateTournament::retarget(bool reinitialise) {
  require(started_, "sst: retarget() before start()");
  if (reinitialise) initialise();
  fitness_.assign(population_.size(), kInf);
  evaluate_all_ = true;
  pending_ = false;
  children_ = 0;
  reset_generations(population_.front());
}

const std::vector<Eigen::VectorXd>& SteadyStateTournament::ask() {
  require(started_, "sst: ask() before start()");
  if (pending_) return candidates_;  // asked twice: the same candidates
  if (evaluate_all_) {
    candidates_ = population_;
  } else {
    make_child();
  }
  pending_ = true;
  return candidates_;
}

void SteadyStateTournament::make_child() {
  // Tournament with replacement; the worst drawn (first one on ties) is
  // replaced by a child of the first two others drawn.
  const int k = parameters_.tournament;
  std::uniform_int_distribution<int> pick(0, parameters_.population - 1);
  std::vector<int> drawn(static_cast<std::size_t>(k));
  for (auto& d : drawn) d = pick(rng_);
  int worst = 0;
  for (int t = 1; t < k; ++t)
    if (fitness_[static_cast<std::size_t>(drawn[static_cast<std::size_t>(t)])] >
        fitness_[static_cast<std::size_t>(drawn[static_cast<std::size_t>(worst)])])
      worst = t;
  int parents[2], found = 0;
  for (int t = 0; t < k && found < 2; ++t)
    if (t != worst) parents[found++] = drawn[static_cast<std::size_t>(t)];
  int a = parents[0], b = parents[1];
  if (fitness_[static_cast<std::size_t>(b)] < fitness_[static_cast<std::size_t>(a)]) std::swap(a, b);

  // Crossover always, operator uniform from the set; then, with the
  // individual mutation probability, one gene re-drawn uniformly.
  const auto& ops = parameters_.crossovers;
  const Crossover op = ops[std::uniform_int_distribution<std::size_t>(0, ops.size() - 1)(rng_)];
  Eigen::VectorXd child = crossover(op, population_[static_cast<std::size_t>(a)],
                                    population_[static_cast<std::size_t>(b)], bounds_, parameters_.crossover, rng_);
  if (std::bernoulli_distribution(parameters_.mutation_probability)(rng_)) {
    const int g = std::uniform_int_distribution<int>(0, bounds_.size() - 1)(rng_);
    child[g] = bounds_.lower[g] + (bounds_.upper[g] - bounds_.lower[g]) *
                                      std::uniform_real_distribution<double>(0, 1)(rng_);
  }
  replace_ = drawn[static_cast<std::size_t>(worst)];
  candidates_.assign(1, std::move(child));
}

void SteadyStateTournament::tell(std::span<const double> fitness) {
  require(pending_, "sst: tell() without a pending ask()");
  require(fitness.size() == candidates_.size(),
          fmt::format("sst: tell(): expected {} fitness values, found {}", candidates_.size(), fitness.size()));
  for (std::size_t i = 0; i < fitness.size(); ++i)
    require(std::isfinite(fitness[i]), fmt::format("sst: tell(): fitness {} is not finite ({})", i, fitness[i]));
  pending_ = false;
  if (evaluate_all_) {
    // The initial (or retargeted) population: its evaluation completes
    // generation 0 and seeds the hall of fame.
    std::copy(fitness.begin(), fitness.end(), fitness_.begin());
    evaluate_all_ = false;
    end_generation(population_, fitness_);
    return;
  }
  population_[static_cast<std::size_t>(replace_)] = std::move(candidates_.front());
  fitness_[static_cast<std::size_t>(replace_)] = fitness[0];
  candidates_.clear();
  if (++children_ == parameters_.population) {
    children_ = 0;
    ++generation_;
    end_generation(population_, fitness_);
  }
}

}  // namespace cgda::sst
