#include "individual_evolution.h"

#include <memory>

#include "cgda/plan.h"
#include "cgda/recognition.h"

namespace cgda::ie {
IndividualEvolution::IndividualEvolution(const Config& config) : options_(read_keys<GoalByGoalOptions>(config)) {}

Termination IndividualEvolution::termination(int n) const { return options_.per_goal(n); }

PluginDescription IndividualEvolution::describe() {
  return {"Individual Evolution (paper Alg. 2): goal by goal, each candidate from the initial state; offline",
          declared_keys<GoalByGoalOptions>(),
          {}};
}

RunResult IndividualEvolution::run(Context& context) {
  check_context(context, "ie");
  const GeneMap& genes = *context.genes;

  // Every candidate: mental execution from the initial state, mental
  // recognition against X_j; each worker on a mental execution of its own.
  const Plan plan = evolve_goal_by_goal(
      context, termination(context.model->n()), options_.reinitialise, [&]() -> GoalFitness {
        std::shared_ptr<MentalExecution> mental = context.mental();
        return [&, mental](const Eigen::VectorXd& goal, const Eigen::VectorXd& u) {
          mental->simulator().reset();
          const double d = point_distance(mental->move(genes, u), goal, context.scales, context.point_metric);
          return feasible_fitness(*mental, d);
        };
      });
  return execute_plan(context, plan, "ie");
}

}  // namespace cgda::ie
