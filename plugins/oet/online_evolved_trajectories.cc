#include "online_evolved_trajectories.h"

#include <algorithm>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/recognition.h"

namespace cgda::oet {
namespace {

std::span<const double> as_span(const Eigen::VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

void check(const Context& c) {
  require(c.model && c.genes && c.optimizer && c.mental && c.perceive && c.execute,
          "oet: the context lacks one of model, genes, optimizer, mental, perceive, execute");
  require(c.model->n() >= 1 && c.model->m() >= 1,
          fmt::format("oet: the action model has {} goals of {} features; expected at least 1 x 1", c.model->n(),
                      c.model->m()));
  require(c.scales.size() == 0 || c.scales.size() == c.model->m(),
          fmt::format("oet: {} feature scales for {} features", c.scales.size(), c.model->m()));
  require(c.genes->size() >= 1, "oet: no genes (DoF = 0)");
}

void check_perception(const Perception& p, const ActionModel& model) {
  require(p.features.size() == model.m(),
          fmt::format("oet: perception has {} features, the action model {}", p.features.size(), model.m()));
}

}  // namespace

OnlineEvolvedTrajectories::OnlineEvolvedTrajectories(const Config& config) {
  otc_ = static_cast<int>(config.get_int("otc", 30));
  if (otc_ < 1)
    config.fail("otc", fmt::format("expected an integer >= 1 (the most motor executions), found {}", otc_));
  termination_.max_generations = static_cast<int>(config.get_int("tc", 300, 0, 1000000));
  termination_.max_stagnation = static_cast<int>(config.get_int("tcf", 75, 1, 1000000));
  termination_.target_fitness = config.get_number("target_fitness", 0.0);
  reinitialise_ = config.get_bool("reinitialise", false);
  if (config.has("window")) window_ = static_cast<int>(config.get_int("window", 1, 1, 1000000));
  // One [strategy] table serves every strategy (cgda-experiment switches only
  // `plugin`): IE's and IET's scale_by is checked but does not apply here.
  config.get_int("scale_by", 1, 1, 1000000);
}

Termination OnlineEvolvedTrajectories::termination() const {
  return termination_.divided_by(otc_);
}

RunResult OnlineEvolvedTrajectories::run(Context& context) {
  check(context);
  const ActionModel& model = *context.model;
  const GeneMap& genes = *context.genes;
  const int n = model.n();
  const Termination per_step = termination();

  // `synced` holds the perceived world; candidates run on clones of it and
  // are destroyed before it.
  auto synced = context.mental();
  std::unique_ptr<MentalExecution> candidate;
  std::vector<Eigen::VectorXd> achieved;
  RunResult result;

  Perception perception = context.perceive();
  check_perception(perception, model);
  int j_prev = 0;
  for (int step = 0; step < otc_; ++step) {
    const int j = localize(perception.features, model.goals, context.scales, j_prev, window_);
    j_prev = j;
    if (j == n - 1) break;  // the final goal X_{n-1} is reached

    synced->simulator().sync(perception.sensors);
    if (step == 0)
      context.optimizer->start(genes.bounds(), context.seed);
    else
      context.optimizer->retarget(reinitialise_);
    const Eigen::VectorXd goal = model.goal(j + 1);
    const Fitness fitness = [&](const Eigen::VectorXd& u) {
      candidate = std::make_unique<MentalExecution>(std::shared_ptr<Simulator>(synced->simulator().clone()),
                                                    model.feature_names);
      return point_distance(candidate->move(genes, as_span(u)), goal, context.scales);
    };
    const EvolutionResult evolved = minimize(*context.optimizer, fitness, per_step);
    candidate.reset();
    result.evaluations += evolved.evaluations;

    Move move;
    move.goal = j + 1;
    move.joints_rad = genes.to_joints(as_span(evolved.best));
    move.evaluations = evolved.evaluations;
    move.fitness = evolved.fitness;
    perception = context.execute(move);
    check_perception(perception, model);
    achieved.push_back(perception.features);
  }
  // How far along the action the world got: the goal the last perception
  // localizes at (eq. 5), counted from 1; n when the final goal is reached.
  result.goals_reached = localize(perception.features, model.goals, context.scales, j_prev, window_) + 1;

  if (achieved.empty()) achieved.push_back(perception.features);
  Eigen::MatrixXd trajectory(static_cast<Eigen::Index>(achieved.size()), model.m());
  for (std::size_t i = 0; i < achieved.size(); ++i) trajectory.row(static_cast<Eigen::Index>(i)) = achieved[i].transpose();
  result.fitness = discrepancy(trajectory, model.goals, context.scales, context.dtw_mode);
  return result;
}

}  // namespace cgda::oet
