// Incrementally Evolved Trajectories (IET, paper Alg. 3, docs/algorithms.md §4): for each
// intermediate goal j, evolve DoF genes U_j; every candidate runs in the
// mental simulator after the chosen U_0 .. U_{j-1}, and its fitness is the
// point distance between the features O_j it reaches and X_j. Offline:
// motor execution of the whole U at the end.
//
// The prefix is not replayed per candidate: one mental simulator follows the
// chosen prefix, and each candidate runs on a clone of it (Simulator::clone).
//
// Config keys ([strategy], or [strategy.iet] for IET's own): tc (300), tcf
// (75), target_fitness (0), scale_by (default n: per goal tc / scale_by and
// tcf / scale_by generations, rounded up, at least 1; paper §V),
// reinitialise (false: one population carried over between goals, as in
// Alg. 3).
//
// RunResult: evaluations; fitness = DTW discrepancy of the features
// perceived after each motor execution against X.
#pragma once

#include "cgda/config.h"
#include "cgda/evolution.h"
#include "cgda/plan.h"
#include "cgda/strategy.h"

namespace cgda::iet {

class IncrementallyEvolvedTrajectories final : public Strategy {
 public:
  explicit IncrementallyEvolvedTrajectories(const Config& config);
  RunResult run(Context& context) override;
  Termination termination(int n) const;  // per goal, for n goals
  static PluginDescription describe();

 private:
  GoalByGoalOptions options_;
};

}  // namespace cgda::iet
