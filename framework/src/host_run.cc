// Host::run(): the strategy's Context (mental execution on clones of the
// simulator, motor execution and sensor perception on the robot), Real
// Iteration Time, progress lines, the run report complete or not, and the
// stop token (Host::request_stop). Host::from_config() is in host.cc.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/checked_optimizer.h"
#include "cgda/error.h"
#include "cgda/host.h"
#include "host_stop.h"

namespace cgda {
namespace {
using Clock = std::chrono::steady_clock;

// What the arm hid of the watched objects over a run (cgda/scene.h,
// arm_cover): the mind, synced to each perception, places the arm and the
// objects where the robot perceived them, and the camera's rays say what of
// each object the links stand in front of. A camera image shows the arm
// there, not the object, so a feature read from it (the wall's paint) is
// misread; a simulated camera, which does not draw the arm, reads the
// object through it. Either way the run says so (once, at its end).
class ArmCoverTally {
 public:
  // Every 8th pixel each way: 1200 rays on a 320 x 240 camera, a fraction
  // to within a few tenths of a percent, in a small part of a move's RIT.
  static constexpr int kStride = 8;

  // False once a scene showed no camera or nothing it watches: that does
  // not change within a run, so a world without them (iron) is not synced
  // and drawn after every move for nothing.
  bool wanted() const { return wanted_; }

  // `mind`: synced to the perception.
  void add(const Simulator& mind) {
    ++perceptions_;
    const Scene scene = mind.scene();
    wanted_ = scene.has_camera && std::any_of(scene.objects.begin(), scene.objects.end(),
                                              [](const SceneObject& o) { return o.watched; });
    for (const ArmCover& c : arm_cover(scene, kStride)) {
      Tally& t = objects_[c.object];
      if (c.covered == 0) continue;
      ++t.perceptions;
      if (c.fraction() > t.worst) t.worst = c.fraction(), t.worst_step = perceptions_;
      for (const auto& [link, count] : c.by_link) t.links[link] += count;
    }
  }

  // One warning per object the arm hid in any perception.
  std::vector<std::string> warnings() const {
    std::vector<std::string> out;
    for (const auto& [object, t] : objects_) {
      if (t.perceptions == 0) continue;
      std::vector<std::pair<std::string, long>> links(t.links.begin(), t.links.end());
      std::stable_sort(links.begin(), links.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
      std::string names;
      for (std::size_t k = 0; k < links.size() && k < 3; ++k) names += (k ? ", " : "") + links[k].first;
      if (links.size() > 3) names += fmt::format(" and {} more", links.size() - 3);
      out.push_back(fmt::format(
          "sensor perception: the arm ({}) stood between the camera and object '{}' in {} of {} perceptions, hiding "
          "up to {:.1f}% of it (after motor execution {}): a camera image shows the arm there, not the object, and "
          "a simulated camera reads the object through the arm",
          names, object, t.perceptions, perceptions_, 100 * t.worst, t.worst_step));
    }
    return out;
  }

 private:
  struct Tally {
    int perceptions = 0, worst_step = 0;
    double worst = 0;
    std::map<std::string, long> links;
  };
  bool wanted_ = true;
  int perceptions_ = 0;
  std::map<std::string, Tally> objects_;
};
}  // namespace

Perception Host::perceive() {
  Perception p;
  p.sensors = robot_->perceive();
  p.features.resize(model_.m());
  // Feature plugins write in turn into their slice of the model's columns;
  // their world estimates are gathered into sensors.world afterwards.
  WorldEstimate world;
  Eigen::Index offset = 0;
  for (std::size_t i = 0; i < features_.size(); ++i) {
    std::span<double> out(p.features.data() + offset, static_cast<std::size_t>(feature_width_[i]));
    std::fill(out.begin(), out.end(), std::numeric_limits<double>::quiet_NaN());
    features_[i]->extract(p.sensors, out, world);
    offset += feature_width_[i];
  }
  for (Eigen::Index j = 0; j < p.features.size(); ++j)
    if (!std::isfinite(p.features[j]))
      throw Error(fmt::format("sensor perception: feature '{}' is not finite ({})",
                              model_.feature_names[static_cast<std::size_t>(j)], p.features[j]));
  for (auto& [key, value] : world) p.sensors.world[key] = std::move(value);
  return p;
}

std::string Host::progress_line(const StepRecord& step, long total_evaluations, bool retry) const {
  std::string line = fmt::format("[{}] goal {}/{}{}  evals {}  fitness {:.3g}  RIT {:.1f} ms", strategy_name_,
                                 step.move.goal + 1, model_.n(), retry ? " (retry)" : "", total_evaluations,
                                 step.move.fitness, step.rit_s * 1e3);
  // The features the config asked for ([run] progress; all by default), by
  // name, against the goal this move aimed at.
  for (const int j : progress_features_) {
    line += fmt::format("  {} {:.4g} (goal {:.4g}", model_.feature_names[static_cast<std::size_t>(j)],
                        step.features[j], model_.goals(step.move.goal, j));
    // The world against the mind, when the strategy predicted the move.
    if (step.divergence.size() > j) line += fmt::format(", world-mind {:+.3g}", step.divergence[j]);
    line += ")";
  }
  return line;
}

void Host::request_stop(const std::string& reason) noexcept {
  try {
    {
      std::lock_guard lock(stop_->mutex);
      if (stop_->requested.load()) return;
      stop_->reason = reason;
    }
    stop_->requested.store(true);
  } catch (...) {
    stop_->requested.store(true);  // no memory for the reason: stop all the same
  }
  if (robot_) robot_->hold();  // none in a host of the mind only
}

bool Host::stop_requested() const { return stop_->requested.load(); }

void Host::check_stop() const {
  if (!stop_->requested.load()) return;
  std::lock_guard lock(stop_->mutex);
  throw Error("stopped by " + stop_->reason);
}

void Host::finish_report() {
  RunReport& report = report_;
  // The verdict, the same for every strategy and whether the run completed.
  report.tolerance.assign(tolerance_.data(), tolerance_.data() + tolerance_.size());
  report.goals = goal_verdicts(model_.goals, report.steps, tolerance_);
  report.goals_reached = static_cast<int>(
      std::count_if(report.goals.begin(), report.goals.end(), [](const GoalRecord& g) { return g.reached; }));
  if (report.steps.empty()) return;
  Eigen::MatrixXd achieved(static_cast<Eigen::Index>(report.steps.size()), model_.m());
  for (std::size_t i = 0; i < report.steps.size(); ++i)
    achieved.row(static_cast<Eigen::Index>(i)) = report.steps[i].features.transpose();
  const double d = discrepancy(achieved, model_.goals, scales_, dtw_mode_);
  if (std::isfinite(d)) report.discrepancy = d;
  const Eigen::VectorXd& last = report.steps.back().features;
  for (int j = 0; j < model_.m(); ++j)
    report.final_features.push_back(
        {model_.feature_names[static_cast<std::size_t>(j)], last[j], model_.goals(model_.n() - 1, j)});
}

RunReport Host::run() {
  require(robot_ != nullptr, "this host was built for the mind only (HostOptions::mind_only): it has no robot to run");
  report_ = RunReport{};
  RunReport& report = report_;
  report.action = action_;
  report.strategy = strategy_name_;
  report.config = config_.source();
  report.seed = seed_;
  report.feature_names = model_.feature_names;
  report.n_goals = model_.n();

  const auto start = Clock::now();
  auto last_motor_end = start;  // RIT of the first step counts from the run start
  long total_evaluations = 0;
  const long evaluations_before = checked_->evaluations();
  std::mutex clone_mutex;

  Context context;
  context.model = &model_;
  context.scales = scales_;
  context.dtw_mode = dtw_mode_;
  context.point_metric = point_metric_;
  context.genes = &genes_;
  context.optimizer = optimizer_.get();
  context.seed = seed_;
  context.threads = threads_;
  context.mental = [this, &clone_mutex] {
    std::shared_ptr<Simulator> copy;
    {
      std::lock_guard lock(clone_mutex);
      copy = adopt<Simulator>(simulator_, simulator_->clone());
    }
    copy->reset();
    return std::make_unique<MentalExecution>(std::move(copy), model_.feature_names, mind_features_);
  };
  // The mind synced to each perception. Each move is made in a copy of it,
  // `guard`, before it is sent: a move whose path takes a link into the
  // world (Simulator::collision()) is never sent, whichever strategy chose
  // it. The arm's cover is drawn from it too.
  std::shared_ptr<Simulator> synced, guard;
  {
    std::lock_guard lock(clone_mutex);
    synced = adopt<Simulator>(simulator_, simulator_->clone());
    guard = adopt<Simulator>(simulator_, simulator_->clone());
  }
  synced->reset();
  context.perceive = [this, &synced] {
    Perception p = perceive();
    synced->sync(p.sensors);
    return p;
  };
  std::vector<double> robot_target(robot_index_.size());
  std::vector<bool> warned(static_cast<std::size_t>(model_.m()), false);  // divergence_warn, once per feature
  ArmCoverTally cover;
  context.execute = [&](const Move& move) {
    const std::size_t joints = genes_.joint_names().size();
    if (move.joints_rad.size() != joints)
      throw Error(fmt::format("motor execution for goal {}: expected {} joint targets, found {}", move.goal,
                              joints, move.joints_rad.size()));
    for (std::size_t i = 0; i < joints; ++i)
      if (!std::isfinite(move.joints_rad[i]))
        throw Error(fmt::format("motor execution for goal {}: joint '{}' target is not finite", move.goal,
                                genes_.joint_names()[i]));
    if (move.goal < 0 || move.goal >= model_.n())
      throw Error(fmt::format("motor execution: goal {} outside the action model's 0..{}", move.goal, model_.n() - 1));
    for (std::size_t k = 0; k < robot_index_.size(); ++k)
      robot_target[k] = move.joints_rad[static_cast<std::size_t>(robot_index_[k])];
    // The host's move number goes with the move (cgda/robot.h): the robot
    // side's count, its interventions and its log follow it.
    const auto move_number = static_cast<std::uint32_t>(report.steps.size() + 1);
    if (!guard->copy_state_from(*synced)) {
      std::lock_guard lock(clone_mutex);
      guard = adopt<Simulator>(simulator_, synced->clone());
    }
    guard->move(move.joints_rad);
    if (const std::optional<Collision> c = guard->collision()) {
      std::vector<double> deg;
      for (double q : c->joints) deg.push_back(q * 180 / M_PI);
      throw Error(fmt::format(
          "motor execution {} (goal {}) not sent: in the mind, its path takes link '{}' into object '{}' by {:.1f} "
          "mm (joints {:.1f} deg){}; the arm holds where it is",
          move_number, move.goal + 1, c->link, c->object, c->depth_m * 1e3, fmt::join(deg, ", "),
          move.fitness >= kInfeasibleFitness ? ": the strategy found no move that keeps the arm out of the world"
                                             : ""));
    }
    // Planning ends here, the move checked and about to go (RIT, below).
    const auto now = Clock::now();
    check_stop();  // no motion once a stop was asked for
    for (const auto& observer : move_observers_) observer(move_number, move);
    robot_->execute(robot_target, move_number);
    // RIT (docs/algorithms.md §7): from the end of one motor execution to the start of the
    // next; the motion itself is excluded, perception and planning are not.
    const double rit_s = std::chrono::duration<double>(now - last_motor_end).count();
    last_motor_end = Clock::now();
    Perception perception = perceive();
    synced->sync(perception.sensors);
    if (cover.wanted()) cover.add(*synced);
    StepRecord step;
    step.move = move;
    step.features = perception.features;
    step.rit_s = rit_s;
    // The world against the mind: what the strategy predicted this move
    // would leave, against what was perceived.
    if (move.predicted.size() == perception.features.size()) {
      step.divergence = perception.features - move.predicted;
      for (Eigen::Index i = 0; i < divergence_warn_.size(); ++i) {
        if (!(std::abs(step.divergence[i]) > divergence_warn_[i]) || warned[static_cast<std::size_t>(i)]) continue;
        warned[static_cast<std::size_t>(i)] = true;
        const std::string w = fmt::format(
            "motor execution {} (goal {}): '{}' perceived {:.4g}, the mind predicted {:.4g}: {:+.4g}, beyond "
            "[run] divergence_warn {:.4g} (said once a run per feature)",
            report.steps.size() + 1, move.goal + 1, model_.feature_names[static_cast<std::size_t>(i)],
            perception.features[i], move.predicted[i], step.divergence[i], divergence_warn_[i]);
        report.warnings.push_back(w);
        if (progress_) *progress_ << "[" << strategy_name_ << "] warning: " << w << std::endl;
      }
    }
    total_evaluations += move.evaluations;
    report.rit_s.push_back(step.rit_s);
    report.steps.push_back(step);
    const bool retry = report.steps.size() >= 2 && report.steps[report.steps.size() - 2].move.goal == move.goal;
    if (progress_) {
      *progress_ << progress_line(step, total_evaluations, retry) << std::endl;
      // Nobody reads the progress any more (`cgda-host ... | head -1`,
      // SIGPIPE ignored): the run stops in order, as on a signal, and keeps
      // its record, instead of running on unseen or dying without it.
      if (progress_->fail()) request_stop("its progress output was closed (EPIPE)");
    }
    for (const auto& observer : observers_) observer(step);
    return perception;
  };

  // The arm's cover, said whether the run completed or not.
  auto say_cover = [&] {
    for (const std::string& w : cover.warnings()) {
      report.warnings.push_back(w);
      if (progress_) *progress_ << "[" << strategy_name_ << "] warning: " << w << std::endl;
    }
  };
  RunResult result;
  try {
    check_stop();  // asked before the run started (while the plugins loaded)
    result = strategy_->run(context);
  } catch (const std::exception& e) {
    const std::string message = e.what();
    // The record of what was done: the steps so far, every evaluation the
    // optimizer was told, the last move's fitness, the goals executed.
    robot_->hold();
    report.complete = false;
    report.error = e.what();
    if (stop_requested()) {
      // The stop, in the host's words, whatever the robot said when its
      // motion was cut short ("motor execution stopped").
      std::string stopped;
      {
        std::lock_guard lock(stop_->mutex);
        stopped = "stopped by " + stop_->reason;
      }
      if (report.error != stopped) report.error = stopped + " (" + report.error + ")";
    }
    report.evaluations = checked_->evaluations() - evaluations_before;
    if (!report.steps.empty()) report.fitness = report.steps.back().move.fitness;
    report.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
    finish_report();
    say_cover();
    if (progress_)
      *progress_ << fmt::format("[{}] {}: {} motor executions, {} evaluations, {:.2f} s; the report is incomplete",
                                strategy_name_, stop_requested() ? "stopped" : "failed", report.steps.size(),
                                report.evaluations, report.wall_time_s)
                 << std::endl;
    // Thrown again as libcgda's own, never as itself: it may have been made
    // by a plugin whose library goes with this host, and a caller that
    // reads it after the host has gone would call into unloaded code.
    if (dynamic_cast<const Error*>(&e) != nullptr) throw Error(message);
    throw std::runtime_error(message);
  }
  report.complete = true;
  report.evaluations = result.evaluations;
  report.fitness = result.fitness;
  report.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  finish_report();
  say_cover();

  if (progress_) {
    // One RIT (host_report.h): the same mean and median as the report,
    // cgda-experiment's table and the summary topic.
    const RitStats rit = rit_stats(report);
    std::string line = fmt::format("[{}] done: {} motor executions, {} intermediate goals ({} reached), {} evaluations",
                                   strategy_name_, report.steps.size(), report.n_goals, report.goals_reached,
                                   report.evaluations);
    // A strategy whose fitness is the run's discrepancy (OET) prints one number, not two names for it.
    if (!report.discrepancy || *report.discrepancy != report.fitness) line += fmt::format(", fitness {:.3g}", report.fitness);
    if (report.discrepancy) line += fmt::format(", discrepancy {:.4g}", *report.discrepancy);
    if (!report.final_features.empty())
      for (const int j : progress_features_) {
        const FinalFeature& f = report.final_features[static_cast<std::size_t>(j)];
        line += fmt::format(", {} {:.4g} (goal {:.4g})", f.name, f.value, f.goal);
      }
    line += fmt::format(", RIT mean {:.1f} ms, median {:.1f} ms, {:.2f} s", rit.mean_s * 1e3, rit.median_s * 1e3,
                        report.wall_time_s);
    *progress_ << line << std::endl;
  }
  return report;
}


}  // namespace cgda
