#include "individual_evolution.h"

#include "cgda/plan.h"
#include "cgda/recognition.h"

namespace cgda::ie {
IndividualEvolution::IndividualEvolution(const Config& config) : settings_(StrategySettings::read(config)) {}

Termination IndividualEvolution::termination(int n) const { return per_goal_termination(settings_, n); }

RunResult IndividualEvolution::run(Context& context) {
  check_context(context, "ie");
  const GeneMap& genes = *context.genes;

  // Every candidate: mental execution from the initial state, mental
  // recognition against X_j.
  auto mental = context.mental();
  const Plan plan = evolve_goal_by_goal(context, termination(context.model->n()), settings_.reinitialise,
                                        [&](const Eigen::VectorXd& goal, const Eigen::VectorXd& u) {
                                          mental->simulator().reset();
                                          return point_distance(mental->move(genes, u), goal, context.scales);
                                        });
  return execute_plan(context, plan, "ie");
}

}  // namespace cgda::ie
