#include "cgda/plan.h"

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/recognition.h"

namespace cgda {

void GoalByGoalOptions::visit(Keys& keys) {
  visit_termination(keys, termination);
  keys("scale_by", scale_by, "what tc and tcf are divided by per goal", {.min = 1, .max = 1000000,
                                                                          .absent = "n, the goals"});
  keys("reinitialise", reinitialise, "a new random population per goal, instead of carrying the last one over");
}

Termination GoalByGoalOptions::per_goal(int n) const { return termination.divided_by(scale_by.value_or(n)); }

Plan evolve_goal_by_goal(Context& context, const Termination& per_goal, bool reinitialise,
                         const GoalFitnessFactory& make_fitness,
                         const std::function<void(const Eigen::VectorXd& genes)>& chosen) {
  const ActionModel& model = *context.model;
  Plan plan;
  Eigen::VectorXd goal;  // X_j, the goal every worker's fitness aims at
  BatchEvaluator evaluator(
      [&]() -> Fitness {
        GoalFitness fitness = make_fitness();
        return [&goal, fitness](const Eigen::VectorXd& u) { return fitness(goal, u); };
      },
      context.threads);
  for (int j = 0; j < model.n(); ++j) {
    // One optimizer for the whole plan: each goal is a new fitness for the
    // population the previous goal left (unless reinitialise).
    if (j == 0)
      context.optimizer->start(context.genes->bounds(), context.seed);
    else
      context.optimizer->retarget(reinitialise);
    goal = model.goal(j);
    const EvolutionResult evolved = minimize(*context.optimizer, evaluator, per_goal);
    plan.evaluations += evolved.evaluations;
    plan.genes.push_back(evolved.best);
    plan.fitness.push_back(evolved.fitness);
    if (chosen) chosen(evolved.best);
  }
  return plan;
}

RunResult execute_plan(Context& context, const Plan& plan, const std::string& who) {
  const ActionModel& model = *context.model;
  const int n = model.n();
  require(static_cast<int>(plan.genes.size()) == n && static_cast<int>(plan.fitness.size()) == n,
          fmt::format("{}: a plan of {} moves ({} fitness values) for {} goals", who, plan.genes.size(),
                      plan.fitness.size(), n));
  // The mind's prediction of each move: the plan run in mental execution
  // from the initial state, before any motor execution (so within the
  // planning gap, not between moves).
  std::vector<Move> moves(static_cast<std::size_t>(n));
  const auto mind = context.mental ? context.mental() : nullptr;
  for (int j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    Move& move = moves[k];
    move.goal = j;
    move.joints_rad = context.genes->to_joints(plan.genes[k]);
    move.evaluations = j == 0 ? plan.evaluations : 0;
    move.fitness = plan.fitness[k];
    if (mind) move.predicted = mind->move(*context.genes, plan.genes[k]);
  }
  Eigen::MatrixXd achieved(n, model.m());
  for (int j = 0; j < n; ++j) {
    const Perception p = context.execute(moves[static_cast<std::size_t>(j)]);
    require(p.features.size() == model.m(),
            fmt::format("{}: perception has {} features, the action model {}", who, p.features.size(), model.m()));
    achieved.row(j) = p.features.transpose();
  }
  RunResult result;
  result.evaluations = plan.evaluations;
  result.fitness = discrepancy(achieved, model.goals, context.scales, context.dtw_mode);
  return result;
}

}  // namespace cgda
