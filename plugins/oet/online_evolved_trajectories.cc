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

OnlineEvolvedTrajectories::OnlineEvolvedTrajectories(const Config& config) {
  termination_ = read_termination(config);
  // Range-checked before narrowing (4294967297 is no otc of 1).
  otc_ = config.get_int_as<int>("otc", 30, 1, 1000000);
  reinitialise_ = config.get_bool("reinitialise", false);
  if (config.has("window")) window_ = config.get_int_as<int>("window", 1, 1, 1000000);
  skip_futile_moves_ = config.get_bool("skip_futile_moves", false);
  reinitialise_on_retry_ = config.get_bool("reinitialise_on_retry", false);
  persist_to_goal_ = config.get_bool("persist_to_goal", false);
  if (config.has("max_move_deg")) {
    max_move_deg_ = config.get_number("max_move_deg", 10.0);
    if (!(*max_move_deg_ > 0) || !std::isfinite(*max_move_deg_))
      config.fail("max_move_deg", fmt::format("expected a finite number of degrees > 0, found {}", *max_move_deg_));
  }
}

PluginDescription OnlineEvolvedTrajectories::describe() {
  auto keys = termination_keys();
  keys.insert(keys.end(), {
      {"otc", "integer", "30", "", "most motor executions, 1 to 1000000; tc and tcf are divided by it per step, "
                                   "rounding up", false},
      {"reinitialise", "bool", "false", "", "a new random population per step, instead of carrying the last one over",
       false},
      {"window", "integer", "", "", "localization looks at most this many goals ahead (eq. 5), 1 to 1000000 "
                                    "(default: all goals)", false},
      {"skip_futile_moves", "bool", "false", "",
       "do not execute a move the mental model predicts to end no nearer the next goal than staying put; search "
       "again instead (not in the paper)", false},
      {"reinitialise_on_retry", "bool", "false", "",
       "a new population when localization repeats its goal (not in the paper)", false},
      {"persist_to_goal", "bool", "false", "",
       "tcf stagnation ends a step only once its best move would reach the next goal; tc/otc still bounds the step "
       "(not in the paper)", false},
      {"max_move_deg", "number", "", "deg",
       "each step searches only genes within this of the perceived pose, a population drawn inside that box "
       "(default: the whole gene range; not in the paper)", false},
  });
  return {"Online Evolved Trajectories (paper Alg. 7): perceive, localize, evolve the next move in the mental "
          "model, execute it; online",
          std::move(keys),
          {}};
}

Termination OnlineEvolvedTrajectories::termination() const {
  return termination_.divided_by(otc_);
}

RunResult OnlineEvolvedTrajectories::run(Context& context) {
  check_context(context, "oet");
  require(static_cast<bool>(context.perceive), "oet: the context lacks perception");
  const ActionModel& model = *context.model;
  const GeneMap& genes = *context.genes;
  const int n = model.n();
  const Termination per_step = termination();

  // `synced` holds the perceived world; every candidate starts from a copy
  // of its state in `candidate` (made once, a clone, then restarted from
  // `synced`), destroyed before it.
  auto synced = context.mental();
  std::unique_ptr<MentalExecution> candidate;
  std::vector<Eigen::VectorXd> achieved;
  RunResult result;

  Perception perception = context.perceive();
  check_perception(perception, model);
  int j_prev = 0;
  long evaluations_since_move = 0;
  for (int step = 0; step < otc_; ++step) {
    const int j = localize(perception.features, model.goals, context.scales, j_prev, window_);
    const bool retry = step > 0 && j == j_prev;
    j_prev = j;
    if (j == n - 1) break;  // the final goal X_{n-1} is reached

    synced->simulator().sync(perception.sensors);
    if (max_move_deg_)
      // A population of its own, inside the reach of this move: the one
      // carried over lies outside the new box.
      context.optimizer->start(move_bounds(genes, perception.sensors, *max_move_deg_),
                               step_seed(context.seed, step));
    else if (step == 0)
      context.optimizer->start(genes.bounds(), context.seed);
    else
      context.optimizer->retarget(reinitialise_ || (reinitialise_on_retry_ && retry));
    const Eigen::VectorXd goal = model.goal(j + 1);
    const Fitness fitness = [&](const Eigen::VectorXd& u) {
      return point_distance(MentalExecution::restart(candidate, *synced).move(genes, u), goal, context.scales);
    };
    // persist_to_goal: a best move nearer X_{j+1} than half the way from X_j
    // is nearer X_{j+1} than X_j (triangle inequality), so localization
    // will say it reached its goal; until then tcf does not end the step.
    const double half_way = 0.5 * point_distance(model.goal(j), goal, context.scales);
    const auto reaches = [half_way](double best) { return best < half_way; };
    const EvolutionResult evolved =
        persist_to_goal_ ? minimize(*context.optimizer, fitness, per_step, reaches)
                         : minimize(*context.optimizer, fitness, per_step);
    result.evaluations += evolved.evaluations;
    evaluations_since_move += evolved.evaluations;
    // Optional, not in the paper: a move the mental model predicts to end no
    // nearer X_{j+1} than staying put (on paint: one that paints no new
    // cell) is not executed; the next step searches again from the same
    // perception. Every executed move adds a row to the achieved trajectory,
    // so a futile one only adds to its DTW discrepancy.
    if (skip_futile_moves_ && evolved.fitness >= point_distance(perception.features, goal, context.scales)) continue;

    Move move;
    move.goal = j + 1;
    move.joints_rad = genes.to_joints(evolved.best);
    move.evaluations = evaluations_since_move;
    evaluations_since_move = 0;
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
