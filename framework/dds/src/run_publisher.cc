// cgda/dds/run_publisher.h.
#include "cgda/dds/run_publisher.h"

#include <exception>
#include <utility>

#include <fmt/format.h>

#include "cgda/dds/ros2.h"

namespace cgda::dds {

ParticipantOptions run_participant_options(const Config& config, const std::string& name) {
  ParticipantOptions options;
  if (auto table = config.optional_section("dds")) options = ParticipantOptions::from_config(*table);
  if (options.name == "cgda") options.name = name;
  if (auto robot = config.optional_section("robot"); robot && robot->get_string("plugin", "") == "ros2")
    options.domain_id = ros2::resolve_domain_id(options.domain_id);
  return options;
}

RunSummaryRecord summary_of(const RunReport& report) {
  RunSummaryRecord out;
  out.complete = report.complete;
  out.error = report.error;
  out.evaluations = report.evaluations;
  out.fitness = report.fitness;
  out.discrepancy = report.discrepancy.value_or(0.0);
  out.goals_reached = report.goals_reached;
  out.final_features = report.final_features;
  const RitStats rit = rit_stats(report);
  out.mean_rit_s = rit.mean_s;
  out.median_rit_s = rit.median_s;
  return out;
}

RunPublisher::RunPublisher(const ParticipantOptions& options, Host& host, Warn warn) : warn_(std::move(warn)) {
  participant_.emplace(options);
  publisher_ = std::make_unique<ProgressPublisher>(*participant_, host.action_name(), host.strategy_name(),
                                                   host.model(), host.scales());
  host.move_observers().push_back([this, &host](std::uint32_t move, const Move& target) {
    publish([&] { publisher_->publish_target(move, target, host.genes().joint_names()); });
  });
  host.observers().push_back([this](const StepRecord& step) { publish([&] { publisher_->publish_step(step); }); });
}

// The publisher before its participant.
RunPublisher::~RunPublisher() { publisher_.reset(); }

template <class F>
void RunPublisher::publish(F&& f) {
  if (failed_) return;
  try {
    f();
  } catch (const std::exception& e) {
    failed_ = true;
    if (warn_) warn_(std::string("DDS progress stops: ") + e.what());
  }
}

void RunPublisher::finish(const RunReport& report, bool say_unacknowledged, std::chrono::duration<double> wait) {
  if (failed_) return;
  try {
    publisher_->publish_summary(summary_of(report));
    if (!publisher_->flush(wait) && say_unacknowledged && warn_)
      warn_(fmt::format("a DDS reader did not acknowledge the run summary within {:g} s", wait.count()));
  } catch (const std::exception& e) {
    if (warn_) warn_(std::string("the DDS run summary: ") + e.what());
  }
}

}  // namespace cgda::dds
