// Offline plans (docs/algorithms.md §4): FTE, IE and IET choose all of U = [U_0 .. U_{n-1}]
// by mental execution first, then hand it to motor execution goal by goal.
// The pieces they share live here, so that the strategies differ only in
// how they plan: IE and IET evolve one goal at a time (Alg. 2 and 3) and
// differ only in the mental state a candidate starts from; FTE evolves the
// whole trajectory at once. All three execute a plan the same way.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cgda/evolution.h"
#include "cgda/strategy.h"

namespace cgda {

// U: the genes chosen for each intermediate goal X_j, before any motor
// execution.
struct Plan {
  std::vector<Eigen::VectorXd> genes;  // U_j [deg], one per goal, in goal order
  std::vector<double> fitness;         // the fitness U_j was chosen with (reported with its move)
  long evaluations = 0;                // spent on planning all of U
};

// The fitness of candidate genes `u` for the intermediate goal X_j (`goal`):
// mental execution, then mental recognition against X_j.
using GoalFitness = std::function<double(const Eigen::VectorXd& goal, const Eigen::VectorXd& u)>;
// Makes one worker's GoalFitness, with a mental execution of its own
// (cgda/evolution.h, BatchEvaluator).
using GoalFitnessFactory = std::function<GoalFitness()>;

// IE and IET's keys, read by each of the two plugins from its own table:
// the termination keys, scale_by (default n: per goal, tc / scale_by and
// tcf / scale_by generations, as the paper does for IET) and reinitialise
// (false: one population carried over between goals, as in Alg. 2).
struct GoalByGoalOptions {
  Termination termination;
  std::optional<int> scale_by;
  bool reinitialise = false;

  // Its keys (cgda/options.h): read_keys<GoalByGoalOptions>(table) reads
  // them, declared_keys<GoalByGoalOptions>() declares them for describe().
  void visit(Keys& keys);
  // The termination for each goal of an action of n goals: tc and tcf
  // divided by scale_by, n when not given (paper §V), as
  // Termination::divided_by() does.
  Termination per_goal(int n) const;
};

// IE and IET: evolves U_j for j = 0 .. n-1 in turn with the context's
// optimizer under `per_goal`: started for X_0 (context.seed), retarget()ed
// for every next goal, with a new population if `reinitialise`, else the
// last one carried over (the paper's Alg. 2 and 3). `chosen(U_j)`, when
// given, runs once U_j is chosen, before goal j+1 is evolved: where IET
// moves its mental prefix on, so that the next goal's candidates start
// after U_0 .. U_j. Candidates are evaluated on context.threads workers,
// each made by `make_fitness` once for the whole plan.
Plan evolve_goal_by_goal(Context& context, const Termination& per_goal, bool reinitialise,
                         const GoalFitnessFactory& make_fitness,
                         const std::function<void(const Eigen::VectorXd& genes)>& chosen = {});

// Motor execution of `plan`: one move per goal in order, the planning's
// evaluations all reported with the first move (an offline plan spends them
// before any), each followed by perception. Returns the run: evaluations =
// plan.evaluations, fitness = DTW discrepancy of the perceived features
// against X; each Move::predicted is the plan run in mental execution from
// the initial state up to that move. A perception without the action model's
// feature count is a cgda::Error naming `who` (the strategy).
RunResult execute_plan(Context& context, const Plan& plan, const std::string& who);

}  // namespace cgda
