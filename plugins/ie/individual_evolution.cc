#include "individual_evolution.h"

#include <algorithm>

#include <fmt/format.h>

#include "cgda/error.h"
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
  const ActionModel& model = *context.model;
  const GeneMap& genes = *context.genes;
  const int n = model.n();
  const Termination per_goal = termination(n);

  auto mental = context.mental();
  std::vector<Eigen::VectorXd> plan;
  std::vector<double> plan_fitness;
  long evaluations = 0;
  for (int j = 0; j < n; ++j) {
    if (j == 0)
      context.optimizer->start(genes.bounds(), context.seed);
    else
      context.optimizer->retarget(reinitialise_);
    const Eigen::VectorXd goal = model.goal(j);
    // Mental execution from the initial state, mental recognition against X_j.
    const Fitness fitness = [&](const Eigen::VectorXd& u) {
      mental->simulator().reset();
      return point_distance(mental->move(genes, u), goal, context.scales);
    };
    const EvolutionResult evolved = minimize(*context.optimizer, fitness, per_goal);
    evaluations += evolved.evaluations;
    plan.push_back(evolved.best);
    plan_fitness.push_back(evolved.fitness);
  }

  Eigen::MatrixXd achieved(n, model.m());
  for (int j = 0; j < n; ++j) {
    Move move;
    move.goal = j;
    move.joints_rad = genes.to_joints(plan[static_cast<std::size_t>(j)]);
    move.evaluations = j == 0 ? evaluations : 0;
    move.fitness = plan_fitness[static_cast<std::size_t>(j)];
    const Perception p = context.execute(move);
    require(p.features.size() == model.m(),
            fmt::format("ie: perception has {} features, the action model {}", p.features.size(), model.m()));
    achieved.row(j) = p.features.transpose();
  }
  RunResult result;
  result.evaluations = evaluations;
  result.fitness = discrepancy(achieved, model.goals, context.scales, context.dtw_mode);
  result.goals_reached = n;
  return result;
}

}  // namespace cgda::ie
