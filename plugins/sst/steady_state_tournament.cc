#include "steady_state_tournament.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/error.h"
#include "cgda/options.h"

namespace cgda::sst {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Keeps a stop quick: the stop is checked between generations, and the
// first one evaluates the whole population (FTE: 10^6 candidates took 64 s).
constexpr int kMaxPopulation = 10000;

std::string joined(const std::vector<std::string>& names) {
  return fmt::format("{}", fmt::join(names, ", "));
}

// Every key SST takes, declared once (cgda/options.h): read from a config,
// declared for describe(), and checked for Parameters made in code.
struct SstKeys {
  Parameters p;
  std::optional<std::vector<std::string>> crossovers;  // the names, as given
  void visit(Keys& keys) {
    keys("population", p.population, "individuals (the paper's 10)", {.min = 2, .max = kMaxPopulation});
    keys("tournament", p.tournament,
         "tournament size, at most `population` (two parents and the one their child replaces)",
         {.min = 3, .max = kMaxPopulation});
    keys("mutation_probability", p.mutation_probability, "probability that a child is mutated", {.min = 0, .max = 1});
    keys("crossovers", crossovers, "the crossover operators to pick from",
         {.absent = "all twelve", .choices = crossover_names()});
    keys("sbx_eta", p.crossover.sbx_eta, "SBX distribution index η", {.min = 0});
    keys("blx_alpha", p.crossover.blx_alpha, "BLX-α: extension α of the parents' interval", {.min = 0});
    keys("blx_ab_alpha", p.crossover.blx_ab_alpha, "BLX-α-β: extension beyond the better parent", {.min = 0});
    keys("blx_ab_beta", p.crossover.blx_ab_beta, "BLX-α-β: extension beyond the worse parent", {.min = 0});
  }
};

// What no key's own range says, for both constructors; `fail(key,
// message)` says where.
template <class Fail>
void validate(const Parameters& p, Fail&& fail) {
  if (p.tournament > p.population)
    fail("tournament", fmt::format("expected an integer in [3, population = {}] (two parents and the one their "
                                   "child replaces), found {}",
                                   p.population, p.tournament));
  if (p.crossovers.empty())
    fail("crossovers", fmt::format("expected at least one operator of: {}", joined(crossover_names())));
}

Parameters read(const Config& config) {
  const auto fail = [&](std::string_view key, const std::string& what) { config.fail(key, what); };
  SstKeys keys = read_keys<SstKeys>(config);
  Parameters& p = keys.p;
  if (keys.crossovers) {
    p.crossovers.clear();
    for (std::size_t i = 0; i < keys.crossovers->size(); ++i) {
      const std::string& name = (*keys.crossovers)[i];
      Crossover op;
      parse_crossover(name, &op);  // a name among the choices: read_keys checked it
      if (std::find(p.crossovers.begin(), p.crossovers.end(), op) != p.crossovers.end())
        fail(fmt::format("crossovers[{}]", i), fmt::format("operator \"{}\" is listed twice", name));
      p.crossovers.push_back(op);
    }
  }
  validate(p, fail);
  return p;
}

}  // namespace

SteadyStateTournament::SteadyStateTournament(const Config& config) : parameters_(read(config)) {}

PluginDescription SteadyStateTournament::describe() {
  return {"Steady State Tournament (docs/algorithms.md §5): the best of a random tournament breed a child that replaces its worst",
          declared_keys<SstKeys>(),
          {}};
}

SteadyStateTournament::SteadyStateTournament(Parameters parameters) : parameters_(std::move(parameters)) {
  check_keys(SstKeys{parameters_, std::nullopt}, "sst");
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
