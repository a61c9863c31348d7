// Private to cgda_dds: the command side of the robot-side world
// (WorldServer): the latest command of each body part as the DDS thread left
// it, the check of one command against its part, and the counting of motor
// executions in the command stream against the positions the world published.
#pragma once

#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cgda/dds/detail/endpoint.h"
#include "cgda/dds/robot_table.h"
#include "cgda/msg/joint_command.h"

namespace cgda::dds::world {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

// One accepted command, for telling motor executions apart: its stamp [s]
// and whether it stands still next to the part's previous command.
struct CommandEvent {
  double stamp_s = 0;
  bool still = false;
};

// The latest command of one body part, as the DDS thread left it.
struct Inbox {
  std::mutex mutex;
  bool fresh = false;
  unsigned long long id = 0;
  // The controller (the one writer the reader takes commands from) and the
  // last id accepted from it: ids increase per controller; a new one (after
  // the last went away or lost its liveliness) starts its own sequence.
  std::optional<detail::WriterId> writer;
  std::vector<std::pair<int, double>> targets;  // (simulator joint, position [rad])
  double max_velocity = 0;
  std::vector<CommandEvent> events;             // since the main loop last looked
  long accepted = 0;
  long refused = 0;
  std::string last_refusal;  // printed by the main loop
};

// Counts motor executions in the command stream (after_step interventions
// need them). The teo driver streams each move as a path that starts where
// the arm is: its first setpoint (every part commanded with one stamp) is,
// to a few microseconds of motion, a position the world published; the
// later ones lead the arm. So a setpoint "at a published position" starts a
// motor execution and ends the one before; the last one of a run ends when
// the arm has been at its command for rest_s. "At" means within
// max_velocity times kStillFor, a few hundred times less than a path's step
// per command (the driver's path slows down at both ends, and it sends no
// setpoint less than half a period before the target, so that its final
// step is not that short either).
class MotorExecutions {
 public:
  static constexpr double kStillFor = 50e-6;  // [s]

  void command(const CommandEvent& e, Clock::time_point arrival) {
    auto& s = setpoints_[e.stamp_s];
    s.still = s.commands == 0 ? e.still : s.still && e.still;
    ++s.commands;
    s.arrival = arrival;
    last_command_ = arrival;
  }

  // Motor executions that ended by `now` (cumulative).
  int update(Clock::time_point now, bool at_goal, double rest_s) {
    // A setpoint is complete once a newer one came, or a few ms after its
    // last command (the parts of one setpoint arrive back to back).
    while (!setpoints_.empty()) {
      const auto first = setpoints_.begin();
      const bool newer = setpoints_.size() > 1;
      if (!newer && now - first->second.arrival < std::chrono::milliseconds(10)) break;
      if (first->second.still && in_progress_) ++ended_;
      in_progress_ = true;
      setpoints_.erase(first);
    }
    if (in_progress_ && setpoints_.empty() && at_goal && Seconds(now - last_command_).count() >= rest_s) {
      ++ended_;
      in_progress_ = false;
    }
    return ended_;
  }

 private:
  struct Setpoint {
    bool still = true;
    int commands = 0;
    Clock::time_point arrival;
  };
  std::map<double, Setpoint> setpoints_;  // by stamp, not yet complete
  bool in_progress_ = false;
  int ended_ = 0;
  Clock::time_point last_command_;
};

// Checks one command against its part; the refusal reason, or empty.
std::string check_command(const RobotPart& part, const msg::JointCommand& c);
// Ids strictly increase per controller: 0, the last accepted id again or
// one below it is refused (the reason), `last` is 0 before the first.
std::string check_command_id(unsigned long long id, unsigned long long last);

// The stopping point of a joint at `position` moving at `velocity` that
// slows down at `acceleration` from now on [rad].
inline double stopping_point(double position, double velocity, double acceleration) {
  return position + velocity * std::abs(velocity) / (2 * acceleration);
}

// One period `dt` of a joint that follows `goal` at up to `speed` and
// `acceleration`: it slows down in time to stop at the goal (the braking
// curve v = sqrt(2 a |d|)) and stops exactly there. The new position and
// velocity.
std::pair<double, double> follow(double position, double velocity, double goal, double speed, double acceleration,
                                 double dt);

// The joint positions the world published lately, for MotorExecutions.
class PublishedPositions {
 public:
  void add(Clock::time_point t, const std::vector<double>& q) {
    std::lock_guard lock(mutex_);
    recent_.emplace_back(t, q);
    while (!recent_.empty() && t - recent_.front().first > std::chrono::seconds(1)) recent_.pop_front();
  }
  // Whether every (joint, position) is within `tolerance` of one published state.
  bool contains(const std::vector<std::pair<int, double>>& targets, double tolerance) const {
    std::lock_guard lock(mutex_);
    if (recent_.empty()) return true;  // nothing published yet: a first command starts a motion
    for (const auto& [t, q] : recent_) {
      bool all = true;
      for (const auto& [i, position] : targets)
        if (!(std::abs(position - q[static_cast<std::size_t>(i)]) <= tolerance)) {
          all = false;
          break;
        }
      if (all) return true;
    }
    return false;
  }

 private:
  mutable std::mutex mutex_;
  std::deque<std::pair<Clock::time_point, std::vector<double>>> recent_;
};

}  // namespace cgda::dds::world
