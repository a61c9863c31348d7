#include "online_evolved_trajectories.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/recognition.h"

namespace cgda::oet {
namespace {

void check_perception(const Perception& p, const ActionModel& model) {
  require(p.features.size() == model.m(),
          fmt::format("oet: perception has {} features, the action model {}", p.features.size(), model.m()));
}

// A seed per step that no other run's steps share: run seed s step k must
// not replay run s+1's step k-1 (plain s + k would), so one splitmix64
// round mixes them.
std::uint64_t step_seed(std::uint64_t seed, int step) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(step + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// The gene bounds narrowed to +-max_move_deg around the perceived pose.
Bounds move_bounds(const GeneMap& genes, const SensorData& sensors, double max_move_deg) {
  const Eigen::VectorXd pose = genes.from_joints(sensors.joint_names, sensors.joint_positions);
  Bounds box = genes.bounds();
  box.lower = box.lower.cwiseMax((pose.array() - max_move_deg).matrix());
  box.upper = box.upper.cwiseMin((pose.array() + max_move_deg).matrix());
  return box;
}

}  // namespace

void OnlineEvolvedTrajectories::Options::visit(Keys& keys) {
  visit_termination(keys, termination);
  keys("otc", otc, "most motor executions; tc and tcf are divided by it per step, rounding up",
       {.min = 1, .max = 1000000});
  keys("reinitialise", reinitialise, "a new random population per step, instead of carrying the last one over");
  keys("window", window, "localization looks at most this many goals ahead (eq. 5)",
       {.min = 1, .max = 1000000, .absent = "all goals"});
  keys("skip_futile_moves", skip_futile_moves,
       "do not execute a move the mental model predicts to end no nearer the next goal than staying put; search "
       "again instead (not in the paper)");
  keys("reinitialise_on_retry", reinitialise_on_retry,
       "a new population when localization repeats its goal (not in the paper)");
  keys("persist_to_goal", persist_to_goal,
       "tcf stagnation ends a step only once its best move would reach the next goal; tc/otc still bounds the step "
       "(not in the paper)");
  keys("max_move_deg", max_move_deg,
       "each step searches only genes within this of the perceived pose, a population drawn inside that box (not "
       "in the paper)",
       {.above = 0, .unit = "deg", .absent = "the whole gene range"});
}

OnlineEvolvedTrajectories::OnlineEvolvedTrajectories(const Config& config) : options_(read_keys<Options>(config)) {}

PluginDescription OnlineEvolvedTrajectories::describe() {
  return {"Online Evolved Trajectories (paper Alg. 7): perceive, localize, evolve the next move in the mental "
          "model, execute it; online",
          declared_keys<Options>(),
          {}};
}

Termination OnlineEvolvedTrajectories::termination() const {
  return options_.termination.divided_by(options_.otc);
}

RunResult OnlineEvolvedTrajectories::run(Context& context) {
  check_context(context, "oet");
  require(static_cast<bool>(context.perceive), "oet: the context lacks perception");
  const ActionModel& model = *context.model;
  const GeneMap& genes = *context.genes;
  const int n = model.n();
  const Termination per_step = termination();

  // `synced` holds the perceived world; every candidate starts from a copy
  // of its state in its worker's `candidate` (made once, a clone, then
  // restarted from `synced`), destroyed before it. Workers only read
  // `synced`; each step aims them at `goal`, X_{j+1}.
  auto synced = context.mental();
  std::unique_ptr<MentalExecution> candidate;  // the chosen move's prediction
  Eigen::VectorXd goal;
  BatchEvaluator evaluator(
      [&]() -> Fitness {
        auto slot = std::make_shared<std::unique_ptr<MentalExecution>>();
        return [&, slot](const Eigen::VectorXd& u) {
          MentalExecution& mental = MentalExecution::restart(*slot, *synced);
          const double d = point_distance(mental.move(genes, u), goal, context.scales, context.point_metric);
          return feasible_fitness(mental, d);
        };
      },
      context.threads);
  std::vector<Eigen::VectorXd> achieved;
  RunResult result;

  Perception perception = context.perceive();
  check_perception(perception, model);
  int j_prev = 0;
  long evaluations_since_move = 0;
  for (int step = 0; step < options_.otc; ++step) {
    const int j = localize(perception.features, model.goals, context.scales, j_prev, options_.window);
    const bool retry = step > 0 && j == j_prev;
    j_prev = j;
    if (j == n - 1) break;  // the final goal X_{n-1} is reached

    synced->simulator().sync(perception.sensors);
    if (options_.max_move_deg)
      // A population of its own, inside the reach of this move: the one
      // carried over lies outside the new box.
      context.optimizer->start(move_bounds(genes, perception.sensors, *options_.max_move_deg),
                               step_seed(context.seed, step));
    else if (step == 0)
      context.optimizer->start(genes.bounds(), context.seed);
    else
      context.optimizer->retarget(options_.reinitialise || (options_.reinitialise_on_retry && retry));
    goal = model.goal(j + 1);
    // persist_to_goal: a best move nearer X_{j+1} than half the way from X_j
    // is nearer X_{j+1} than X_j (triangle inequality), so localization
    // will say it reached its goal; until then tcf does not end the step.
    // (Under point_metric l1 the half way is measured in l1 too, and
    // localization's l2 may then still see X_j as nearer.)
    const double half_way = 0.5 * point_distance(model.goal(j), goal, context.scales, context.point_metric);
    const auto reaches = [half_way](double best) { return best < half_way; };
    const EvolutionResult evolved =
        options_.persist_to_goal ? minimize(*context.optimizer, evaluator, per_step, reaches)
                                 : minimize(*context.optimizer, evaluator, per_step);
    result.evaluations += evolved.evaluations;
    evaluations_since_move += evolved.evaluations;
    // Every candidate took a link into the world (feasible_fitness): no
    // move of this step can be sent, and none is; the host holds the arm.
    if (evolved.fitness >= kInfeasibleFitness)
      throw Error(fmt::format("oet: step {} (towards goal {}): each of its {} candidate moves takes the arm into the "
                              "world in the mind, so there is no feasible move to send",
                              step + 1, j + 2, evolved.evaluations));
    // Optional, not in the paper: a move the mental model predicts to end no
    // nearer X_{j+1} than staying put (on paint: one that paints no new
    // cell) is not executed; the next step searches again from the same
    // perception. Every executed move adds a row to the achieved trajectory,
    // so a futile one only adds to its DTW discrepancy.
    if (options_.skip_futile_moves &&
        evolved.fitness >= point_distance(perception.features, goal, context.scales, context.point_metric))
      continue;

    Move move;
    move.goal = j + 1;
    move.joints_rad = genes.to_joints(evolved.best);
    move.evaluations = evaluations_since_move;
    evaluations_since_move = 0;
    move.fitness = evolved.fitness;
    // The mind's prediction: the chosen candidate from the synced state (a
    // mental move, not an evaluation the optimizer is told of).
    move.predicted = MentalExecution::restart(candidate, *synced).move(genes, evolved.best);
    perception = context.execute(move);
    check_perception(perception, model);
    achieved.push_back(perception.features);
  }

  if (achieved.empty()) achieved.push_back(perception.features);
  Eigen::MatrixXd trajectory(static_cast<Eigen::Index>(achieved.size()), model.m());
  for (std::size_t i = 0; i < achieved.size(); ++i) trajectory.row(static_cast<Eigen::Index>(i)) = achieved[i].transpose();
  result.fitness = discrepancy(trajectory, model.goals, context.scales, context.dtw_mode);
  return result;
}

}  // namespace cgda::oet
