#include "individual_evolution.h"

#include "cgda/plan.h"
#include "cgda/recognition.h"

namespace cgda::ie {
IndividualEvolution::IndividualEvolution(const Config& config) {
  const auto settings = StrategySettings::read(config);
  termination_ = settings.termination;
  scale_by_ = settings.scale_by;
  reinitialise_ = settings.reinitialise;
}

Termination IndividualEvolution::termination(int n) const {
  const int by = scale_by_.value_or(n);
  return termination_.divided_by(by);
}

RunResult IndividualEvolution::run(Context& context) {
  check_context(context, "ie");
  const GeneMap& genes = *context.genes;

  // Every candidate: mental execution from the initial state, mental
  // recognition against X_j.
  auto mental = context.mental();
  const Plan plan = evolve_goal_by_goal(context, termination(context.model->n()), reinitialise_,
                                        [&](const Eigen::VectorXd& goal, const Eigen::VectorXd& u) {
                                          mental->simulator().reset();
                                          return point_distance(mental->move(genes, u), goal, context.scales);
                                        });
  return execute_plan(context, plan, "ie");
}

}  // namespace cgda::ie
