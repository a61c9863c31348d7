// Private to cgda_dds: the command side of the robot-side world
// (WorldServer): the latest command of each body part as the DDS thread left
// it, the check of one command against its part, and the counting of motor
// executions in the command stream against the positions the world published.
#pragma once

#include <chrono>
#include <cstdint>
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

// One accepted command, for telling motor executions apart: the host's move
// number it carries (0: none), its stamp [s], whether it stands still next
// to the part's previous command, and whether it is the first from a new
// controller (another writer than the part's last one).
struct CommandEvent {
  std::uint32_t move = 0;
  double stamp_s = 0;
  bool still = false;
  bool new_controller = false;
};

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

  // Takes one command for `part` from `writer` (on the DDS thread): checked
  // against the part (check_command) and its controller's id sequence, and
  // refused while `estop_refusal` is not empty (why, in words). `joints`
  // are the simulator's, in its order; `published` tells whether the
  // command stands at a position the world published (a move's start).
  void take(const RobotPart& part, const std::vector<std::string>& joints, const msg::JointCommand& c,
            const detail::WriterId& from, const PublishedPositions& published, const std::string& estop_refusal);
};

// Counts motor executions in the command stream (after_step interventions,
// the log and the stats need them), and numbers each one that ends.
//
// By number: a command that carries the host's move number (JointCommand.
// move > 0, as the dds_robot driver sends) belongs to that move. A number other
// than the current move's starts a new move and ends the current one; so
// does the first command of a new controller once the current move is over
// (a new run numbers from 1 again). Commands of a move that is over (a
// resend of its target) start nothing. A move ends, and is numbered, once.
//
// By timing, for commands without a number (0: a person jogging, another
// vendor's controller): the dds_robot driver's way of streaming a move is a path
// that starts where the arm is: its first setpoint (every part commanded
// with one stamp) is, to a few microseconds of motion, a position the
// world published; the later ones lead the arm. So a setpoint "at a
// published position" starts a motor execution and ends the one before.
// "At" means within max_velocity times kStillFor, a few hundred times less
// than a path's step per command. Under load a stalled stream can split a
// move in two this way; numbered commands cannot.
//
// Either way the last move of a run ends when the arm has been at its
// command for rest_s.
class MotorExecutions {
 public:
  static constexpr double kStillFor = 50e-6;  // [s]

  void command(const CommandEvent& e, Clock::time_point arrival) {
    last_command_ = arrival;
    if (e.move == 0) {
      auto& s = setpoints_[e.stamp_s];
      s.still = s.commands == 0 ? e.still : s.still && e.still;
      ++s.commands;
      s.arrival = arrival;
      return;
    }
    flush_setpoints();  // unnumbered ones before it came first
    const bool new_move = !numbered_ || e.move != current_ || (e.new_controller && !in_progress_);
    if (!new_move) return;
    if (in_progress_) end();
    numbered_ = true;
    current_ = e.move;
    in_progress_ = true;
  }

  // The numbers of the motor executions that ended by `now` since the last
  // call, in order: the host's move number, or for a move without one the
  // count of moves so far.
  std::vector<int> update(Clock::time_point now, bool at_goal, double rest_s) {
    // An unnumbered setpoint is complete once a newer one came, or a few
    // ms after its last command (the parts of one setpoint arrive back to
    // back).
    while (!setpoints_.empty()) {
      const bool newer = setpoints_.size() > 1;
      if (!newer && now - setpoints_.begin()->second.arrival < std::chrono::milliseconds(10)) break;
      take_first_setpoint();
    }
    if (in_progress_ && setpoints_.empty() && at_goal && Seconds(now - last_command_).count() >= rest_s) end();
    return std::exchange(ended_now_, {});
  }

  int ended() const { return ended_; }  // motor executions over so far

 private:
  struct Setpoint {
    bool still = true;
    int commands = 0;
    Clock::time_point arrival;
  };

  void take_first_setpoint() {
    // A still setpoint starts a move; so does any when none is in
    // progress or the one in progress was numbered.
    const auto first = setpoints_.begin();
    if (first->second.still || numbered_ || !in_progress_) {
      if (in_progress_) end();
      numbered_ = false;
      in_progress_ = true;
    }
    setpoints_.erase(first);
  }
  void flush_setpoints() {
    while (!setpoints_.empty()) take_first_setpoint();
  }
  void end() {
    ++ended_;
    ended_now_.push_back(numbered_ ? static_cast<int>(current_) : ended_);
    in_progress_ = false;
  }

  std::map<double, Setpoint> setpoints_;  // unnumbered, by stamp, not yet complete
  bool in_progress_ = false;
  bool numbered_ = false;       // the current (or last) move came with a number
  std::uint32_t current_ = 0;   // its number
  int ended_ = 0;
  std::vector<int> ended_now_;  // since update() last returned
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


}  // namespace cgda::dds::world
