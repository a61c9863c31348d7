// The hall-of-fame and stagnation bookkeeping of a generational optimizer
// (SST, DE): what Optimizer::generation(), stagnation(), best_fitness() and
// best() report, kept once here so that every such optimizer updates them
// the same way, at generation ends on strict improvement (docs/algorithms.md §5), which
// is what minimize()'s tcf counts.
//
// An optimizer derives from HallOfFameOptimizer instead of Optimizer, counts
// its own generations in generation_, calls reset_generations() from
// retarget() and end_generation() whenever a generation ends (the initial
// population's evaluation included, as generation 0). Header-only, so that
// an out-of-tree optimizer can use it with the installed headers alone.
#pragma once

#include <algorithm>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "cgda/optimizer.h"

namespace cgda {

class HallOfFameOptimizer : public Optimizer {
 public:
  int generation() const override { return generation_; }
  int stagnation() const override { return stagnation_; }
  double best_fitness() const override { return best_fitness_; }
  const Eigen::VectorXd& best() const override { return best_; }

 protected:
  // A new fitness (start, retarget): nothing evaluated before counts, so
  // generation 0, no stagnation and no best yet. best() is `placeholder`
  // until the first generation ends, since the interface hands out a
  // reference that must always be valid.
  void reset_generations(const Eigen::VectorXd& placeholder) {
    generation_ = 0;
    stagnation_ = 0;
    best_fitness_ = std::numeric_limits<double>::infinity();
    best_ = placeholder;
  }

  // A generation ended with `population` and its `fitness` (same order):
  // its fittest individual (the first on ties) enters the hall of fame if
  // strictly fitter than the best so far; otherwise stagnation grows.
  void end_generation(const std::vector<Eigen::VectorXd>& population, std::span<const double> fitness) {
    const auto it = std::min_element(fitness.begin(), fitness.end());
    if (*it < best_fitness_) {
      best_fitness_ = *it;
      best_ = population[static_cast<std::size_t>(it - fitness.begin())];
      stagnation_ = 0;
    } else {
      ++stagnation_;
    }
  }

  // Completed generations since start/retarget; what makes a generation is
  // the optimizer's, so it counts them itself.
  int generation_ = 0;

 private:
  int stagnation_ = 0;
  double best_fitness_ = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_;
};

}  // namespace cgda
