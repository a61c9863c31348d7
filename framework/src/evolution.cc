#include "cgda/evolution.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda {
namespace {

std::string describe(const Eigen::VectorXd& genes) {
  std::ostringstream out;
  out << genes.transpose();
  return out.str();
}

}  // namespace

Termination Termination::divided_by(int parts) const {
  require(parts >= 1, fmt::format("termination: cannot divide tc and tcf by {}", parts));
  const auto share = [parts](int budget) { return std::max(1, (budget + parts - 1) / parts); };
  return {share(max_generations), share(max_stagnation), target_fitness};
}

EvolutionResult minimize(Optimizer& optimizer, const Fitness& fitness, const Termination& termination,
                         const std::function<bool(double)>& settled) {
  require(termination.max_generations >= 0,
          fmt::format("termination: max_generations must be >= 0, found {}", termination.max_generations));
  require(termination.max_stagnation >= 1,
          fmt::format("termination: max_stagnation must be >= 1, found {}", termination.max_stagnation));
  EvolutionResult result;
  std::vector<double> scores;
  // The initial population's evaluation completes generation 0; each later
  // generation is one more pass (paper §V: f = 0, tc, tcf).
  bool evaluated_initial = false;
  while (true) {
    if (evaluated_initial) {
      if (optimizer.best_fitness() <= termination.target_fitness) break;
      if (optimizer.generation() >= termination.max_generations) break;
      if (optimizer.stagnation() >= termination.max_stagnation && (!settled || settled(optimizer.best_fitness())))
        break;
    }
    const auto& candidates = optimizer.ask();
    require(!candidates.empty(), "optimizer: ask() returned no candidate");
    scores.resize(candidates.size());
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const double f = fitness(candidates[i]);
      if (!std::isfinite(f))
        throw Error(fmt::format("fitness is not finite ({}) for genes [{}]", f, describe(candidates[i])));
      scores[i] = f;
    }
    result.evaluations += static_cast<long>(candidates.size());
    optimizer.tell(scores);
    // Generations end inside tell(); after the first tell the initial
    // population is evaluated and the hall of fame holds its best. Checks run
    // after every tell, but generation() and stagnation() only change at
    // generation ends, so a run stops at a generation boundary.
    evaluated_initial = true;
  }
  result.best = optimizer.best();
  result.fitness = optimizer.best_fitness();
  result.generations = optimizer.generation();
  return result;
}

}  // namespace cgda
