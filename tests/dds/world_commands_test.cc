// The robot side's command checks (world::check_command) and its count of
// motor executions (world::MotorExecutions, private to cgda_dds): by the host's move number where commands carry one,
// so that a stalled command stream cannot split a move; by the stream's
// timing where they do not, as before. Driven with hand-made command events
// and a clock of the test's own, so nothing here depends on scheduling.
#include <chrono>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "world_commands.h"

namespace cgda::dds::world {
namespace {

using namespace std::chrono_literals;
using testing::ElementsAre;
using testing::IsEmpty;

constexpr double kRest = 0.1;  // rest_s [s]

struct Stream {
  MotorExecutions count;
  Clock::time_point now{};  // the test's clock
  double stamp = 0;         // the commands' stamps [s]

  // One command of a setpoint, `dt` after the previous one.
  void command(std::uint32_t move, bool still, Clock::duration dt = 10ms, bool new_controller = false) {
    now += dt;
    stamp += Seconds(dt).count();
    count.command({move, stamp, still, new_controller}, now);
  }
  // The loop's look at the count, `dt` later, with the arm at its goal or not.
  std::vector<int> update(bool at_goal, Clock::duration dt = 0ms) {
    now += dt;
    return count.update(now, at_goal, kRest);
  }
};

// The failure the numbers exist for: a move whose stream stalls long enough
// for the arm to catch up, so that its next setpoint is at a position the
// world already published. By timing that setpoint starts a second move;
// by number it is the same move.
TEST(MotorExecutions, AStalledStreamSplitsAMoveByTimingButNotByNumber) {
  for (const std::uint32_t move : {0u, 1u}) {
    Stream s;
    std::vector<int> ended;
    auto look = [&](bool at_goal, Clock::duration dt) {
      for (const int n : s.update(at_goal, dt)) ended.push_back(n);
    };
    s.command(move, /*still=*/true);  // the path starts where the arm is
    s.command(move, false);
    look(false, 0ms);
    s.command(move, /*still=*/true, 80ms);  // after the stall: where the arm caught up
    s.command(move, false);
    look(false, 20ms);
    s.command(move, false);
    look(true, 200ms);
    if (move == 0)
      EXPECT_THAT(ended, ElementsAre(1, 2)) << "timing: the stall split the move";
    else
      EXPECT_THAT(ended, ElementsAre(1)) << "by number: one move";
  }
}

// Each move is named by the host's number, whatever number the first one
// this world sees has; a new number ends the move before.
TEST(MotorExecutions, NamesEachMoveByTheHostsNumber) {
  Stream s;
  s.command(3, true);
  s.command(3, false);
  EXPECT_THAT(s.update(false), IsEmpty());
  s.command(4, true);  // move 4 starts: move 3 is over
  EXPECT_THAT(s.update(false), ElementsAre(3));
  s.command(4, false);
  EXPECT_THAT(s.update(true, 50ms), IsEmpty());  // at its goal, not yet for rest_s
  EXPECT_THAT(s.update(true, 60ms), ElementsAre(4));
  EXPECT_THAT(s.update(true, 1s), IsEmpty());  // over once
  EXPECT_EQ(s.count.ended(), 2);
}

// A move that ended (rest_s at its goal) ends only once: a resend of its
// target with its number, as the teo driver sends when the arm is slow,
// starts nothing; the next number does.
TEST(MotorExecutions, AResendOfAMoveThatEndedStartsNothing) {
  Stream s;
  s.command(1, true);
  s.command(1, false);
  EXPECT_THAT(s.update(true, 150ms), ElementsAre(1));
  s.command(1, false, 300ms);  // the resend
  EXPECT_THAT(s.update(true, 500ms), IsEmpty());
  s.command(2, true);
  s.command(2, false);
  EXPECT_THAT(s.update(true, 150ms), ElementsAre(2));
  EXPECT_EQ(s.count.ended(), 2);
}

// A new run numbers from 1 again: after a run of one move, the next
// controller's move 1 is a new move, although its number is the same;
// the first command of the new controller on a second part, arriving
// while that move is in progress, is part of it.
TEST(MotorExecutions, ANewControllerAfterAMoveEndedStartsANewMoveWithTheSameNumber) {
  Stream s;
  s.command(1, true);
  EXPECT_THAT(s.update(true, 150ms), ElementsAre(1));
  s.command(1, true, 2s, /*new_controller=*/true);
  s.command(1, true, 0ms, /*new_controller=*/true);  // its other part
  s.command(1, false);
  EXPECT_THAT(s.update(true, 150ms), ElementsAre(1));
  EXPECT_EQ(s.count.ended(), 2);
}

// Without numbers (another vendor's controller, a person jogging), moves
// are counted from the stream's timing as before: a setpoint at a
// published position starts one, and each is numbered by the count.
TEST(MotorExecutions, CountsUnnumberedMovesByTheStreamsTiming) {
  Stream s;
  s.command(0, true);
  s.command(0, false);
  s.command(0, false);
  EXPECT_THAT(s.update(false, 20ms), IsEmpty());
  s.command(0, true);  // the next move starts where the last one ended
  s.command(0, false);
  EXPECT_THAT(s.update(false, 20ms), ElementsAre(1));
  EXPECT_THAT(s.update(true, 150ms), ElementsAre(2));
  EXPECT_EQ(s.count.ended(), 2);
}

msg::JointCommand command(const std::string& part, std::vector<std::string> names) {
  msg::JointCommand c;
  c.part(part);
  c.id(1);
  c.positions(std::vector<double>(names.size(), 0.1));
  c.names(std::move(names));
  c.max_velocity(1.0);
  return c;
}

// A command is for this part, and names each joint once: a second target
// for one joint, or a command meant for another part on this topic, is
// refused, never half obeyed. Names from the wire are clipped and escaped.
TEST(CheckCommand, RefusesAJointNamedTwiceAndAnotherPartsCommand) {
  RobotPart arm;
  arm.name = "rightArm";
  arm.joints = {"r_shoulder_pitch", "r_elbow_pitch"};
  EXPECT_EQ(check_command(arm, command("rightArm", {"r_elbow_pitch", "r_shoulder_pitch"})), "");
  EXPECT_EQ(check_command(arm, command("rightArm", {"r_elbow_pitch", "r_elbow_pitch"})),
            "joint 'r_elbow_pitch' is named twice");
  EXPECT_EQ(check_command(arm, command("leftArm", {"r_elbow_pitch"})), "its part is 'leftArm', not 'rightArm'");
  const std::string flood = check_command(arm, command("rightArm", {std::string(100000, 'x') + "\x1b[2J"}));
  EXPECT_LT(flood.size(), 300u) << flood.substr(0, 300);
  EXPECT_THAT(flood, testing::HasSubstr("(100004 bytes)"));
  EXPECT_EQ(check_command(arm, command("rightArm", {"\x1b[2J"})).find('\x1b'), std::string::npos);
}

// An inbox keeps the latest accepted command of its part: targets by the
// simulator's joint order, ids increasing per controller (a new controller
// starts its own sequence), and nothing while the e-stop is engaged; each
// refusal is counted and worded for the log.
TEST(Inbox, TakesTheControllersLatestCommandAndCountsEachRefusal) {
  RobotPart arm;
  arm.name = "rightArm";
  arm.command_topic = "teo/rightArm/command";
  arm.joints = {"r_shoulder_pitch", "r_elbow_pitch"};
  const std::vector<std::string> joints = {"waist", "r_shoulder_pitch", "r_elbow_pitch"};
  PublishedPositions published;
  published.add(Clock::now(), {0.0, 0.1, 0.1});
  const detail::WriterId first{1}, second{2};
  Inbox inbox;
  msg::JointCommand c = command("rightArm", {"r_elbow_pitch", "r_shoulder_pitch"});
  c.positions({0.3, 0.2});
  c.move(4);
  inbox.take(arm, joints, c, first, published, "");
  EXPECT_TRUE(inbox.fresh);
  EXPECT_EQ(inbox.accepted, 1);
  EXPECT_THAT(inbox.targets, ElementsAre(std::pair(2, 0.3), std::pair(1, 0.2)));
  ASSERT_EQ(inbox.events.size(), 1u);
  EXPECT_EQ(inbox.events[0].move, 4u);
  EXPECT_FALSE(inbox.events[0].still);  // 0.3 and 0.2 were not published
  EXPECT_TRUE(inbox.events[0].new_controller);

  inbox.take(arm, joints, c, first, published, "");  // the same id again
  EXPECT_EQ(inbox.refused, 1);
  EXPECT_EQ(inbox.last_refusal, "command 1 on 'teo/rightArm/command' refused: id 1 repeats the last accepted id");
  c.id(2);
  inbox.take(arm, joints, c, first, published, "the e-stop is engaged");
  EXPECT_EQ(inbox.refused, 2);
  EXPECT_THAT(inbox.last_refusal, testing::EndsWith("refused: the e-stop is engaged"));
  EXPECT_EQ(inbox.accepted, 1);

  // Another controller numbers from 1 again; its command at a published
  // position stands still.
  c.id(1);
  c.positions({0.1, 0.1});
  inbox.take(arm, joints, c, second, published, "");
  EXPECT_EQ(inbox.accepted, 2);
  EXPECT_EQ(inbox.writer, std::optional(second));
  ASSERT_EQ(inbox.events.size(), 2u);
  EXPECT_TRUE(inbox.events[1].still);
  EXPECT_TRUE(inbox.events[1].new_controller);
}

}  // namespace
}  // namespace cgda::dds::world
