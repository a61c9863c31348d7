#include "full_trajectory_evolution.h"

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/recognition.h"

namespace cgda::fte {
namespace {

}  // namespace

FullTrajectoryEvolution::FullTrajectoryEvolution(const Config& config) {
  termination_ = StrategySettings::read(config).termination;
}

RunResult FullTrajectoryEvolution::run(Context& context) {
  check_context(context, "fte");
  const ActionModel& model = *context.model;
  const GeneMap& genes = *context.genes;
  const int n = model.n(), dof = genes.size();

  // U = [U_0 .. U_{n-1}], each U_j within the gene bounds.
  const Bounds one = genes.bounds();
  Bounds bounds{Eigen::VectorXd(dof * n), Eigen::VectorXd(dof * n)};
  for (int j = 0; j < n; ++j) {
    bounds.lower.segment(j * dof, dof) = one.lower;
    bounds.upper.segment(j * dof, dof) = one.upper;
  }
  context.optimizer->start(bounds, context.seed);

  // Mental execution from the initial state, then mental recognition (eq. 3).
  auto mental = context.mental();
  Eigen::MatrixXd observed(n, model.m());
  const Fitness fitness = [&](const Eigen::VectorXd& u) {
    mental->simulator().reset();
    for (int j = 0; j < n; ++j)
      observed.row(j) = mental->move(genes, std::span<const double>(u.data() + j * dof, static_cast<std::size_t>(dof)))
                            .transpose();
    return discrepancy(observed, model.goals, context.scales, context.dtw_mode);
  };
  const EvolutionResult evolved = minimize(*context.optimizer, fitness, termination_);

  // Motor execution of the planned U.
  Eigen::MatrixXd achieved(n, model.m());
  for (int j = 0; j < n; ++j) {
    Move move;
    move.goal = j;
    move.joints_rad =
        genes.to_joints(std::span<const double>(evolved.best.data() + j * dof, static_cast<std::size_t>(dof)));
    move.evaluations = j == 0 ? evolved.evaluations : 0;
    move.fitness = evolved.fitness;
    const Perception p = context.execute(move);
    require(p.features.size() == model.m(),
            fmt::format("fte: perception has {} features, the action model {}", p.features.size(), model.m()));
    achieved.row(j) = p.features.transpose();
  }
  RunResult result;
  result.evaluations = evolved.evaluations;
  result.fitness = discrepancy(achieved, model.goals, context.scales, context.dtw_mode);
  result.goals_reached = n;
  return result;
}

}  // namespace cgda::fte
