// Driving an optimizer: the loop every strategy shares, so that evaluation
// counting, NaN checks and the paper's termination conditions live once.
#pragma once

#include <functional>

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

// Runs ask/tell until a termination condition holds. The optimizer must be
// started (and retargeted, if the fitness changed). A non-finite fitness is a
// cgda::Error naming the candidate.
// `settled`, when given, decides whether stagnation may end the run: tcf
// counts only while settled(best fitness) holds (OET's persist_to_goal:
// a step does not give up on a move that would not reach its goal);
// tc and the target still apply.
EvolutionResult minimize(Optimizer& optimizer, const Fitness& fitness, const Termination& termination,
                         const std::function<bool(double)>& settled = {});

}  // namespace cgda
