#include "cgda/evolution.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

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

struct BatchEvaluator::Pool {
  explicit Pool(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

BatchEvaluator::BatchEvaluator(FitnessFactory make, int threads) : make_(std::move(make)), threads_(threads) {
  require(threads >= 1, fmt::format("evaluation: expected at least 1 thread, found {}", threads));
  require(static_cast<bool>(make_), "evaluation: no fitness");
  if (threads_ > 1) pool_ = std::make_unique<Pool>(threads_);
}

BatchEvaluator::BatchEvaluator(Fitness fitness) : threads_(1) {
  require(static_cast<bool>(fitness), "evaluation: no fitness");
  workers_.push_back(std::move(fitness));
}

BatchEvaluator::~BatchEvaluator() = default;

void BatchEvaluator::evaluate(const std::vector<Eigen::VectorXd>& candidates, std::vector<double>& scores) {
  const std::size_t count = candidates.size();
  scores.resize(count);
  const std::size_t shares = std::min(static_cast<std::size_t>(threads_), count);
  while (workers_.size() < std::max<std::size_t>(shares, 1)) workers_.push_back(make_());
  if (shares <= 1) {
    for (std::size_t i = 0; i < count; ++i) scores[i] = workers_[0](candidates[i]);
    return;
  }
  // Share w: candidates [count * w / shares, count * (w + 1) / shares), on
  // worker w alone. The first share that failed holds the first failing
  // candidate: shares are in candidate order.
  std::vector<std::exception_ptr> errors(shares);
  pool_->arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, shares, 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t w = range.begin(); w != range.end(); ++w) {
            try {
              for (std::size_t i = count * w / shares; i < count * (w + 1) / shares; ++i)
                scores[i] = workers_[w](candidates[i]);
            } catch (...) {
              errors[w] = std::current_exception();
            }
          }
        },
        tbb::simple_partitioner());
  });
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

EvolutionResult minimize(Optimizer& optimizer, const Fitness& fitness, const Termination& termination,
                         const std::function<bool(double)>& settled) {
  BatchEvaluator one(fitness);
  return minimize(optimizer, one, termination, settled);
}

EvolutionResult minimize(Optimizer& optimizer, BatchEvaluator& evaluator, const Termination& termination,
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
    evaluator.evaluate(candidates, scores);
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (!std::isfinite(scores[i]))
        throw Error(fmt::format("fitness is not finite ({}) for genes [{}]", scores[i], describe(candidates[i])));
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
