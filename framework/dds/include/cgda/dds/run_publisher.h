// A host's run on DDS (docs/topics.md), so that any run can be followed from
// outside (cgda-echo cgda/progress): the action model at start, the chosen
// move before each motor execution, one progress sample after it, the
// summary at the end. A publishing error is said once and never stops the
// run. cgda-host makes one per run; cgda-view reads the same participant
// options to follow it.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/progress_publisher.h"
#include "cgda/host.h"

namespace cgda::dds {

// The participant of a run's config: its optional [dds] table, else the
// localhost-only defaults; "cgda" renamed to `name`. With a ROS 2 robot the
// run's topics share its domain: ROS_DOMAIN_ID after CGDA_DOMAIN, as the
// ros2 robot plugin reads it (docs/ros2.md). The one place that rule lives.
ParticipantOptions run_participant_options(const Config& config, const std::string& name);

// The summary sample of a report (complete or not).
RunSummaryRecord summary_of(const RunReport& report);

class RunPublisher {
 public:
  using Warn = std::function<void(const std::string&)>;
  // Joins the domain and publishes the host's action model; the host's
  // observers then publish each target and step. Errors here are thrown
  // (a run that asked for DDS and cannot have it does not start).
  RunPublisher(const ParticipantOptions& options, Host& host, Warn warn);
  ~RunPublisher();
  RunPublisher(const RunPublisher&) = delete;
  RunPublisher& operator=(const RunPublisher&) = delete;

  // The summary, then up to `wait` for the readers to acknowledge it, so
  // that a follower gets it before the process goes. Warns (a reader that
  // did not acknowledge only if `say_unacknowledged`), never throws.
  void finish(const RunReport& report, bool say_unacknowledged = true,
              std::chrono::duration<double> wait = std::chrono::seconds(2));
  bool failed() const { return failed_; }

 private:
  template <class F>
  void publish(F&& f);
  Warn warn_;
  std::optional<Participant> participant_;
  std::unique_ptr<ProgressPublisher> publisher_;
  bool failed_ = false;
};

}  // namespace cgda::dds
