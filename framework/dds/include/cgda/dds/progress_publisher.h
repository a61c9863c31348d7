// Publishes a run as it goes, for tools that join at any time (cgda-echo,
// dashboards, another vendor's DDS): the action model once, one progress
// sample per motor execution, and the run summary at the end, on
// cgda/action_model, cgda/progress, cgda/summary, and the chosen move
// before each motor execution on cgda/target (latched QoS, see
// docs/topics.md), and progress and summary again as std_msgs/String JSON
// lines on rt/cgda/progress and rt/cgda/summary for ROS 2's tools
// (docs/ros2.md). Plain C++ in, so the host never sees a DDS type.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "cgda/action_model.h"
#include "cgda/dds/participant.h"
#include "cgda/host_report.h"
#include "cgda/strategy.h"

namespace cgda::dds {

struct RunSummaryRecord {
  long evaluations = 0;
  double fitness = 0;          // final fitness the strategy achieved
  double discrepancy = 0;      // DTW discrepancy of the achieved trajectory (docs/algorithms.md §7)
  int goals_reached = 0;
  // Every feature of the model, in order, or none (no motor execution).
  std::vector<FinalFeature> final_features;
  // RIT as cgda::rit_stats() gives it: mean and median of the planning gaps [s].
  double mean_rit_s = 0;
  double median_rit_s = 0;
  bool complete = true;  // false: stopped or failed after the run started (the report's "complete")
  std::string error;     // why it is incomplete; empty when complete
};

class ProgressPublisher {
 public:
  // Publishes the action model at once. `scales` has model.m() entries or is
  // empty (all 1). Non-finite goals or scales are a cgda::Error.
  ProgressPublisher(const Participant& participant, std::string action, std::string strategy,
                    const ActionModel& model, const Eigen::VectorXd& scales = {});
  ~ProgressPublisher();
  ProgressPublisher(const ProgressPublisher&) = delete;
  ProgressPublisher& operator=(const ProgressPublisher&) = delete;

  // One motor execution: step counter and total evaluations accumulate here.
  // Features must have model.m() finite values; fitness and RIT finite.
  void publish_step(const StepRecord& step);
  void publish_summary(const RunSummaryRecord& summary);
  // The mind's chosen move, before the motor execution `move` (1-based)
  // starts, on cgda/target: its goal (0-based, as Move's; published 1-based)
  // and its joint targets by name. Non-finite targets are a cgda::Error.
  void publish_target(std::uint32_t move, const Move& target, const std::vector<std::string>& joint_names);
  // Waits (at most `timeout`) until the readers matched now acknowledged
  // every sample so far: call before the process exits, so that a tool that
  // is following the run also gets the summary. False on timeout.
  bool flush(std::chrono::duration<double> timeout);

  int steps() const;
  long evaluations() const;  // sum of the steps' evaluations so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgda::dds
