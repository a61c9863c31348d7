// Driving an optimizer: the loop every strategy shares, so that evaluation
// counting, NaN checks and the paper's termination conditions live once.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "cgda/optimizer.h"

namespace cgda {

// Paper §V: stop at best fitness <= target, after max_generations, or after
// max_stagnation generations without strict improvement.
struct Termination {
  int max_generations = 300;  // tc
  int max_stagnation = 75;    // tcf
  double target_fitness = 0;  // f = 0

  // The budget of one of `parts` sub-problems (IET: n goals, OET: otc
  // steps): tc and tcf divided by parts, rounded up and at least 1, so that
  // the paper's tcf = 75 over otc = 30 gives 3 generations (docs/algorithms.md §4).
  Termination divided_by(int parts) const;
};

struct EvolutionResult {
  Eigen::VectorXd best;
  double fitness = 0;
  long evaluations = 0;
  int generations = 0;
};

using Fitness = std::function<double(const Eigen::VectorXd& genes)>;

// Makes one worker's fitness. Each worker owns what it evaluates on (its own
// mental execution, a clone), so that workers share nothing they write.
using FitnessFactory = std::function<Fitness()>;

// Evaluates the candidates of one ask(): on the calling thread with one
// worker, or cut into contiguous shares, one per worker, evaluated at once
// on `threads` threads ([optimizer] threads). Workers are made on the
// calling thread when first needed (at most one per candidate of the
// largest batch). A candidate's fitness must depend on the candidate alone
// (every worker restarts from the same mental state, noise included), so
// that the scores, and so the run, are the same whatever the thread count.
// An error from a worker is rethrown after the batch, the one of the first
// candidate in order, so that which error is seen does not depend on
// timing either.
class BatchEvaluator {
 public:
  BatchEvaluator(FitnessFactory make, int threads);
  explicit BatchEvaluator(Fitness fitness);  // one worker: this fitness
  ~BatchEvaluator();
  BatchEvaluator(const BatchEvaluator&) = delete;
  BatchEvaluator& operator=(const BatchEvaluator&) = delete;

  int threads() const { return threads_; }
  // scores[i] = fitness of candidates[i]; scores is resized.
  void evaluate(const std::vector<Eigen::VectorXd>& candidates, std::vector<double>& scores);

 private:
  struct Pool;
  FitnessFactory make_;
  int threads_ = 1;
  std::vector<Fitness> workers_;
  std::unique_ptr<Pool> pool_;  // the threads, when more than one
};

// Runs ask/tell until a termination condition holds. The optimizer must be
// started (and retargeted, if the fitness changed). A non-finite fitness is a
// cgda::Error naming the candidate.
// `settled`, when given, decides whether stagnation may end the run: tcf
// counts only while settled(best fitness) holds (OET's persist_to_goal:
// a step does not give up on a move that would not reach its goal);
// tc and the target still apply.
EvolutionResult minimize(Optimizer& optimizer, BatchEvaluator& evaluator, const Termination& termination,
                         const std::function<bool(double)>& settled = {});
// The same with one worker.
EvolutionResult minimize(Optimizer& optimizer, const Fitness& fitness, const Termination& termination,
                         const std::function<bool(double)>& settled = {});

}  // namespace cgda
