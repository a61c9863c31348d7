#include "incrementally_evolved_trajectories.h"

#include <algorithm>
#include <memory>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/recognition.h"

namespace cgda::iet {
namespace {

std::span<const double> as_span(const Eigen::VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

void check(const Context& c) {
  require(c.model && c.genes && c.optimizer && c.mental && c.execute,
          "iet: the context lacks one of model, genes, optimizer, mental, execute");
  require(c.model->n() >= 1 && c.model->m() >= 1,
          fmt::format("iet: the action model has {} goals of {} features; expected at least 1 x 1", c.model->n(),
                      c.model->m()));
  require(c.scales.size() == 0 || c.scales.size() == c.model->m(),
          fmt::format("iet: {} feature scales for {} features", c.scales.size(), c.model->m()));
  require(c.genes->size() >= 1, "iet: no genes (DoF = 0)");
}

}  // namespace

IncrementallyEvolvedTrajectories::IncrementallyEvolvedTrajectories(const Config& config) {
  termination_.max_generations = static_cast<int>(config.get_int("tc", 300, 0, 1000000));
  termination_.max_stagnation = static_cast<int>(config.get_int("tcf", 75, 1, 1000000));
  termination_.target_fitness = config.get_number("target_fitness", 0.0);
  if (config.has("scale_by")) scale_by_ = static_cast<int>(config.get_int("scale_by", 1, 1, 1000000));
  reinitialise_ = config.get_bool("reinitialise", false);
  // One [strategy] table serves every strategy (cgda-experiment switches only
  // `plugin`): the other strategies' keys are checked but do not apply here.
  config.get_int("otc", 30, 1, 1000000);
  config.get_int("window", 1, 1, 1000000);
}

Termination IncrementallyEvolvedTrajectories::termination(int n) const {
  const int by = scale_by_.value_or(n);
  return termination_.divided_by(by);
}

RunResult IncrementallyEvolvedTrajectories::run(Context& context) {
  check(context);
  const ActionModel& model = *context.model;
  const GeneMap& genes = *context.genes;
  const int n = model.n();
  const Termination per_goal = termination(n);

  // `prefix` has executed the chosen U_0 .. U_{j-1}; it outlives every clone
  // made from it (and so keeps the simulator's library loaded).
  auto prefix = context.mental();
  std::unique_ptr<MentalExecution> candidate;
  std::vector<Eigen::VectorXd> plan;
  std::vector<double> plan_fitness;
  long evaluations = 0;
  for (int j = 0; j < n; ++j) {
    if (j == 0)
      context.optimizer->start(genes.bounds(), context.seed);
    else
      context.optimizer->retarget(reinitialise_);
    const Eigen::VectorXd goal = model.goal(j);
    const Fitness fitness = [&](const Eigen::VectorXd& u) {
      candidate = std::make_unique<MentalExecution>(std::shared_ptr<Simulator>(prefix->simulator().clone()),
                                                    model.feature_names);
      return point_distance(candidate->move(genes, as_span(u)), goal, context.scales);
    };
    const EvolutionResult evolved = minimize(*context.optimizer, fitness, per_goal);
    candidate.reset();
    evaluations += evolved.evaluations;
    prefix->move(genes, as_span(evolved.best));
    plan.push_back(evolved.best);
    plan_fitness.push_back(evolved.fitness);
  }

  Eigen::MatrixXd achieved(n, model.m());
  for (int j = 0; j < n; ++j) {
    Move move;
    move.goal = j;
    move.joints_rad = genes.to_joints(as_span(plan[static_cast<std::size_t>(j)]));
    move.evaluations = j == 0 ? evaluations : 0;
    move.fitness = plan_fitness[static_cast<std::size_t>(j)];
    const Perception p = context.execute(move);
    require(p.features.size() == model.m(),
            fmt::format("iet: perception has {} features, the action model {}", p.features.size(), model.m()));
    achieved.row(j) = p.features.transpose();
  }
  RunResult result;
  result.evaluations = evaluations;
  result.fitness = discrepancy(achieved, model.goals, context.scales, context.dtw_mode);
  result.goals_reached = n;
  return result;
}

}  // namespace cgda::iet
