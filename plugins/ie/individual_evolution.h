// Individual Evolution (IE, paper Alg. 2, docs/algorithms.md §4): for each intermediate
// goal j, evolve DoF genes U_j; every candidate runs in the mental simulator
// from the initial state, and its fitness is the point distance between the
// features O_j it reaches and X_j. Offline, like the paper's pseudocode and
// IET: all of U is planned first, then U_0 .. U_{n-1} are executed in order.
//
// Config keys ([strategy], or [strategy.ie] for IE's own): tc (300), tcf
// (75), target_fitness (0),
// scale_by (default n: per goal, tc / scale_by and tcf / scale_by
// generations, rounded up, at least 1, as the paper does for IET),
// reinitialise (false: the population is initialised once and carried over
// between goals, as in Alg. 2; true: drawn anew for every goal).
//
// RunResult: evaluations = passes through mental recognition; fitness = DTW
// discrepancy of the features perceived after each motor execution against
// X.
#pragma once

#include "cgda/config.h"
#include "cgda/evolution.h"
#include "cgda/plan.h"
#include "cgda/strategy.h"

namespace cgda::ie {

class IndividualEvolution final : public Strategy {
 public:
  explicit IndividualEvolution(const Config& config);
  RunResult run(Context& context) override;
  // The per-goal termination for an action of n goals.
  Termination termination(int n) const;
  static PluginDescription describe();

 private:
  GoalByGoalOptions options_;
};

}  // namespace cgda::ie
