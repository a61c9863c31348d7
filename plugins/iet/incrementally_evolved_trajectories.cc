#include "incrementally_evolved_trajectories.h"

#include <memory>

#include "cgda/plan.h"
#include "cgda/recognition.h"

namespace cgda::iet {
IncrementallyEvolvedTrajectories::IncrementallyEvolvedTrajectories(const Config& config)
    : options_(read_keys<GoalByGoalOptions>(config)) {}

Termination IncrementallyEvolvedTrajectories::termination(int n) const { return options_.per_goal(n); }

PluginDescription IncrementallyEvolvedTrajectories::describe() {
  return {"Incrementally Evolved Trajectories (paper Alg. 3): goal by goal, each candidate after the chosen "
          "prefix; offline",
          declared_keys<GoalByGoalOptions>(),
          {}};
}

RunResult IncrementallyEvolvedTrajectories::run(Context& context) {
  check_context(context, "iet");
  const ActionModel& model = *context.model;
  const GeneMap& genes = *context.genes;

  // `prefix` has executed the chosen U_0 .. U_{j-1}; every candidate starts
  // from a copy of its state in its worker's `candidate` (a clone made
  // once, then restarted from `prefix`), which it outlives (and so keeps
  // the simulator's library loaded). Workers only read `prefix`.
  auto prefix = context.mental();
  const Plan plan = evolve_goal_by_goal(
      context, termination(model.n()), options_.reinitialise,
      [&]() -> GoalFitness {
        auto candidate = std::make_shared<std::unique_ptr<MentalExecution>>();
        return [&, candidate](const Eigen::VectorXd& goal, const Eigen::VectorXd& u) {
          MentalExecution& mental = MentalExecution::restart(*candidate, *prefix);
          const double d = point_distance(mental.move(genes, u), goal, context.scales, context.point_metric);
          return feasible_fitness(mental, d);
        };
      },
      [&](const Eigen::VectorXd& chosen) {
        // The prefix moves on so that goal j+1's candidates start after U_j.
        prefix->move(genes, chosen);
      });
  return execute_plan(context, plan, "iet");
}

}  // namespace cgda::iet
