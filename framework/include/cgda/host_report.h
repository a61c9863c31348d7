// The machine-readable record of one run: what the host measured while a
// strategy drove the robot (per motor execution: goal, joints, perceived
// features, evaluations, fitness, Real Iteration Time) and the summary
// figures (discrepancy of the achieved trajectory, paper eq. 3).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cgda/strategy.h"

namespace cgda {

// One feature at the end of a run: what was perceived after the last motor
// execution, and the action model's last goal X_n for it (docs/algorithms.md §2), so that
// a reader sees how close the run came without knowing what the feature is.
struct FinalFeature {
  std::string name;
  double value = 0;
  double goal = 0;
};

// One intermediate goal's verdict (docs/algorithms.md §7), the same for
// every strategy: goal j is reached when the features perceived after the
// last move aimed at it are all within the action's tolerance of X_j. A
// goal no move aimed at is not reached.
struct GoalRecord {
  int goal = 0;               // index j, 0-based (1-based in JSON, as the console)
  int step = -1;              // index in steps of the last move aimed at it; -1: none
  Eigen::VectorXd target;     // X_j, model order
  Eigen::VectorXd perceived;  // after that move; empty when none
  Eigen::VectorXd error;      // perceived - target; empty when none
  bool reached = false;
};

// The verdict of every goal of `goals` (n x m) for the steps of a run,
// with `tolerance` (m, > 0, in the features' units).
std::vector<GoalRecord> goal_verdicts(const Eigen::MatrixXd& goals, const std::vector<StepRecord>& steps,
                                      const Eigen::VectorXd& tolerance);

struct RunReport {
  std::string action;                    // [action] name
  std::string strategy;                  // strategy plugin name
  std::string config;                    // the config file (or source label)
  std::uint64_t seed = 0;
  std::vector<std::string> feature_names;  // model column order
  int n_goals = 0;
  std::vector<double> tolerance;  // [action] tolerance, one per feature, model order
  std::vector<GoalRecord> goals;  // one per goal, in goal order
  int goals_reached = 0;          // of goals, those reached
  long evaluations = 0;                  // as the strategy reports them
  double fitness = 0;                    // final fitness the strategy achieved
  // DTW of the perceived features after each step against the model, with
  // the configured scales and mode; empty when no motor execution happened.
  std::optional<double> discrepancy;
  // Every feature of the model, in column order; empty when no motor
  // execution happened (nothing was perceived).
  std::vector<FinalFeature> final_features;
  std::vector<double> rit_s;             // Real Iteration Time before each step
  std::vector<StepRecord> steps;
  double wall_time_s = 0;
  // Whether the strategy ran to its end. A run stopped (SIGINT, SIGTERM) or
  // failed after it started (a robot stream gone quiet, a strategy that
  // threw) is reported all the same, incomplete: the steps done so far, the
  // evaluations made, and `error` saying why ("stopped by SIGINT", or the
  // error's message); empty when complete.
  bool complete = false;
  std::string error;
  // What the run noticed as it went, e.g. a divergence beyond [run]
  // divergence_warn (also on the progress stream).
  std::vector<std::string> warnings;

  // The final feature named `name`, or nullptr (no such feature, or no step).
  const FinalFeature* final_feature(std::string_view name) const;
};

// RIT of a run as every tool reports it (console, report, table.md, the
// summary topic): the mean and the median of its planning gaps, the Real
// Iteration Times before the motor executions that evaluations were spent on
// (docs/algorithms.md §7). An offline strategy has one gap (its whole plan),
// OET one per move. All zero when no gap was planned.
struct RitStats {
  double mean_s = 0;
  double median_s = 0;
  int gaps = 0;
};
RitStats rit_stats(const RunReport& report);

// The report as JSON (UTF-8, one object; numbers finite, absent values null).
// "final_features" is a list in feature order of {"name", "value", "goal"} objects;
// steps[].features is a list in feature_names order; steps[].goal numbers the
// goal 1..n, as the paper's X_1..X_n, the console and cgda/progress do.
std::string to_json(const RunReport& report);
// Writes to_json() with write_file_atomically() (cgda/atomic_file.h): a
// reader never sees half a report; a path that is not a regular file (a
// folder, a symbolic link, a FIFO) is refused. Errors name the file.
void write_report(const RunReport& report, const std::filesystem::path& file);

// One line of cgda-host's --log (JSON Lines, docs/cli.md): step `index`
// (1-based) of `report`'s run, as it was recorded, one JSON object without
// a newline: {"run", "step", "goal", "joints_rad", "features" and "divergence" (objects by
// feature name), "evaluations", "fitness", "rit_s", "time_s"}. `run` names the run (its start time).
std::string to_json_line(const RunReport& report, const std::string& run, std::size_t index, double time_s);

}  // namespace cgda
