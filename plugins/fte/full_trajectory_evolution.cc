#include "full_trajectory_evolution.h"

#include <memory>

#include "cgda/plan.h"
#include "cgda/recognition.h"

namespace cgda::fte {

FullTrajectoryEvolution::FullTrajectoryEvolution(const Config& config) {
  termination_ = read_termination(config);
}

PluginDescription FullTrajectoryEvolution::describe() {
  return {"Full Trajectory Evolution (paper Alg. 1): one individual is the whole trajectory, fitness its DTW "
          "discrepancy; offline",
          termination_keys(),
          {}};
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

  // Mental execution from the initial state, then mental recognition (eq. 3),
  // on each worker's own mental execution and trajectory.
  BatchEvaluator evaluator(
      [&]() -> Fitness {
        std::shared_ptr<MentalExecution> mental = context.mental();
        auto observed = std::make_shared<Eigen::MatrixXd>(n, model.m());
        return [&, mental, observed](const Eigen::VectorXd& u) {
          mental->simulator().reset();
          for (int j = 0; j < n; ++j)
            observed->row(j) =
                mental->move(genes, std::span<const double>(u.data() + j * dof, static_cast<std::size_t>(dof)))
                    .transpose();
          return feasible_fitness(*mental, discrepancy(*observed, model.goals, context.scales, context.dtw_mode));
        };
      },
      context.threads);
  const EvolutionResult evolved = minimize(*context.optimizer, evaluator, termination_);

  // Motor execution of the planned U: the one evolved vector cut into the
  // genes of its n goals, each move reported with the whole trajectory's
  // fitness (FTE has no fitness per goal).
  Plan plan;
  plan.evaluations = evolved.evaluations;
  for (int j = 0; j < n; ++j) {
    plan.genes.push_back(evolved.best.segment(j * dof, dof));
    plan.fitness.push_back(evolved.fitness);
  }
  return execute_plan(context, plan, "fte");
}

}  // namespace cgda::fte
